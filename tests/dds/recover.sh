#!/usr/bin/env bash
# The operator's explicit recovery over DDS: `anguilla teleop --sim --headless` with a drive
# fault injected (--fault fault:2@5: joint 2 sends EMCY 0x2310 and enters fault 5 s into the
# run). The safety supervisor stops every drive and says so on rt/eel/safety (latched:
# `anguilla echo` gets the current state); the robot stays STOPPED while nobody asks; `anguilla
# recover` resets the faults and re-enables the drives (exit 0, "recovered"); the state is OK
# with one recovery, and a second recover, with nothing stopped, says so (exit 0); the eel then
# swims again on a Twist stream. Every wait is on the event (the run log, the bus), bounded.
source "$(dirname "$0")/lib.sh"
log="$work/teleop.jsonl"

"$ANGUILLA" teleop --sim --fast --headless --no-cache --fault fault:2@5 --log "$log" \
  >"$work/out.txt" 2>"$work/err.txt" &
eel=$!
watch "$eel" "anguilla teleop"
show() {
  echo "--- stderr:" >&2; tail -30 "$work/err.txt" >&2
  echo "--- safety, faults, step ends and bus events in the log:" >&2
  grep -E '"event":"(safety|fault|step_end|teleop|bus)"' "$log" >&2 || true
}
fail_context() { show; }
# safety: the latest state on rt/eel/safety (0 OK, 1 DEGRADED, 2 STOPPED), recoveries, stops.
safety() {
  "$ANGUILLA" echo eel/safety --json -n 1 --timeout 60 >"$work/safety.json" || return 1
  "$PY" -c "import json; s=json.loads(open('$work/safety.json').readline()); print(s['state'], s['recoveries'], s['stops'])"
}
safety_is() {  # safety_is STATE
  local got
  got=$(safety) || return 1
  echo "rt/eel/safety: state, recoveries, stops = $got"
  [[ ${got%% *} == "$1" ]]
}
# wait_log SECONDS PY_CONDITION: until the log's events `ev` satisfy the condition.
wait_log() { wait_until "$1" "the log to show: $2" log_shows "$log" "$2"; }
# log_value PY_EXPRESSION: the expression over the log's events `ev`, printed.
log_value() { "$PY" -c "import json; ev=[json.loads(l) for l in open('$log')]; print($1)"; }

# The robot's first safety state is OK (from its log: on the bus it may be gone by the time a
# reader comes, the fault being due 5 s into the run).
wait_log 60 "[e['state'] for e in ev if e['event']=='safety'][:1] == ['OK']"
echo "ok: the robot is up, safety OK"

wait_until 120 "rt/eel/safety to say STOPPED after the injected fault" safety_is 2
echo "ok: STOPPED after the injected fault"
# Nobody asks: still stopped 3 s of the robot's time later (an observation: nothing may
# change it, however long the wait takes).
wait_log 60 "any(e['event']=='safety' and e['state']=='STOPPED' for e in ev)"
t_stop=$(log_value "min(e['t'] for e in ev if e['event']=='safety' and e['state']=='STOPPED')")
wait_log 60 "any(e['event']=='state' and e['t'] >= $t_stop + 3 for e in ev)"
read -r state recoveries stops <<<"$(safety)"
[[ $state == 2 && $recoveries == 0 && $stops == 1 ]] || fail "not still stopped: $state $recoveries $stops"
echo "ok: still STOPPED 3 s later, no recovery without a command"

out=$("$ANGUILLA" recover --reason "dds test" --timeout 60) || fail "recover: exit $? ($out)"
[[ $out == "recovered: eel is OK"* ]] || fail "recover said: $out"
echo "ok: $out"
read -r state recoveries stops <<<"$(safety)"
[[ $state == 0 && $recoveries == 1 ]] || fail "after recovery: state $state, recoveries $recoveries"
# Nothing stopped now: a recover says so and leaves the robot alone.
out=$("$ANGUILLA" recover --timeout 60) || fail "recover with nothing stopped: exit $? ($out)"
[[ $out == "nothing to recover"* ]] || fail "recover with nothing stopped said: $out"
echo "ok: $out"

# It swims again: a Twist stream (written once teleop's reader matched it) moves the simulated
# truth; the log is complete once the deadman stopped the eel after the stream's last sample.
back_ok="[e['state'] for e in ev if e['event']=='safety'][-1] == 'OK' and any(e['event']=='safety' and e['state']=='STOPPED' for e in ev)"
wait_log 60 "$back_ok"
t_rec=$(log_value "max(e['t'] for e in ev if e['event']=='safety' and e['state']=='OK')")
publish_matched "$log" rt/eel/cmd_vel '{"linear":{"x":0.15}}' --count 120 --rate 10 >/dev/null ||
  fail "publish cmd_vel"
swims="[e['t'] for e in ev if e['event']=='command' and e['command']=='cmd_vel' and e['requested'][0]==0.15]"
wait_log 60 "$swims and any(e['event']=='command' and e['command']=='deadman' and e['t'] > max($swims) for e in ev)"
kill -TERM "$eel"
wait_exit "$eel" 60 "anguilla teleop (after SIGTERM)" || true
"$PY" - "$log" "$t_rec" <<'PYEOF' || fail "no motion after the recovery"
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
