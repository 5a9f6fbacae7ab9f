#!/usr/bin/env bash
# The operator's explicit recovery over DDS: `anguilla teleop --sim --headless` with a drive
# fault injected (--fault fault:2@20: joint 2 sends EMCY 0x2310 and enters fault). The safety
# supervisor stops every drive and says so on rt/eel/safety (latched: `anguilla echo` gets the
# current state); the robot stays STOPPED while nobody asks; `anguilla recover` resets the
# faults and re-enables the drives (exit 0, "recovered"); the state is OK with one recovery;
# the eel then swims again on a Twist stream. A recover with nothing stopped says so (exit 0).
source "$(dirname "$0")/lib.sh"
log="$work/teleop.jsonl"

"$ANGUILLA" teleop --sim --fast --headless --no-cache --fault fault:2@20 --log "$log" \
  >"$work/out.txt" 2>"$work/err.txt" &
eel=$!
show() {
  echo "--- stderr:" >&2; tail -30 "$work/err.txt" >&2
  echo "--- safety, faults and step ends in the log:" >&2
  grep -E '"event":"(safety|fault|step_end|teleop)"' "$log" >&2 || true
}
# safety_state: the latest state on rt/eel/safety (0 OK, 1 DEGRADED, 2 STOPPED).
safety() {
  "$ANGUILLA" echo eel/safety --json -n 1 --timeout 30 >"$work/safety.json" || { show; fail "no safety status"; }
  "$PY" -c "import json; s=json.loads(open('$work/safety.json').readline()); print(s['state'], s['recoveries'], s['stops'])"
}
wait_state() {  # wait_state STATE SECONDS
  local deadline=$((SECONDS + $2)) got
  while ((SECONDS < deadline)); do
    got=$(safety)
    [[ ${got%% *} == "$1" ]] && return 0
    sleep 0.5
  done
  show
  fail "safety state never $1 (last: $got)"
}

wait_state 0 30
echo "ok: the robot is up, safety OK"
out=$("$ANGUILLA" recover --timeout 20) || { show; fail "recover with nothing stopped: exit $?"; }
[[ $out == "nothing to recover"* ]] || fail "recover with nothing stopped said: $out"
echo "ok: $out"

wait_state 2 60
echo "ok: STOPPED after the injected fault"
sleep 3  # nobody asks: it stays stopped
read -r state recoveries stops <<<"$(safety)"
[[ $state == 2 && $recoveries == 0 && $stops == 1 ]] || { show; fail "not still stopped: $state $recoveries $stops"; }
echo "ok: still STOPPED 3 s later, no recovery without a command"

out=$("$ANGUILLA" recover --reason "dds test" --timeout 30) || { show; fail "recover: exit $? ($out)"; }
[[ $out == "recovered: eel is OK"* ]] || { show; fail "recover said: $out"; }
echo "ok: $out"
read -r state recoveries stops <<<"$(safety)"
[[ $state == 0 && $recoveries == 1 ]] || { show; fail "after recovery: state $state, recoveries $recoveries"; }

# It swims again: a Twist stream moves the simulated truth.
t_rec=$("$PY" -c "import json; print(max(e['t'] for e in map(json.loads, open('$log')) if e['event']=='safety' and e['state']=='OK'))")
"$ANGUILLA" publish eel/cmd_vel '{"linear":{"x":0.15}}' --count 120 --rate 10 --wait-readers 1 \
  --timeout 60 >/dev/null || fail "publish cmd_vel"
sleep 3
kill -TERM "$eel"
wait "$eel" || true
"$PY" - "$log" "$t_rec" <<'PYEOF' || { show; fail "no motion after the recovery"; }
import json, math, sys
ev = [json.loads(l) for l in open(sys.argv[1])]
t_rec = float(sys.argv[2])
states = [e for e in ev if e["event"] == "state" and e["t"] >= t_rec and "truth" in e]
assert states, "no state lines after the recovery"
a, b = states[0]["truth"], states[-1]["truth"]
moved = math.hypot(b[0] - a[0], b[1] - a[1])
assert moved > 0.3, f"moved {moved:.3f} m after the recovery"
story = [e["state"] for e in ev if e["event"] == "safety"]
assert story[0] == "OK" and "STOPPED" in story and story[-1] == "OK", story
print(f"ok: swam {moved:.2f} m after the recovery; safety story {story}")
PYEOF
echo "recover: all checks passed"
