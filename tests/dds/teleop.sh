#!/usr/bin/env bash
# DDS teleop from other processes: `anguilla teleop --sim --headless` follows a stream of
# geometry_msgs Twist samples on rt/eel/cmd_vel (`anguilla publish`); NaN, huge and stale
# commands are rejected and counted (exact counts: cmd_vel is reliable); a publisher that dies
# mid-stream triggers the deadman stop (teleop.deadman_s, 0.5 s) and the joints are held;
# the mission status says teleop has the eel. Waits are on conditions, generous timeouts.
source "$(dirname "$0")/lib.sh"
: "${STALE_TWIST:?}"
log="$work/teleop.jsonl"

"$ANGUILLA" teleop --sim --fast --headless --no-cache --log "$log" >"$work/out.txt" 2>"$work/err.txt" &
eel=$!
show() {
  echo "--- stderr:" >&2; tail -30 "$work/err.txt" >&2
  echo "--- faults and step ends in the log:" >&2
  grep -E '"event":"(fault|step_end|summary|teleop)"' "$log" >&2 || true
}
pub() { "$ANGUILLA" publish eel/cmd_vel "$@" --wait-readers 1 --timeout 60 >/dev/null; }
# wait_log PY_CONDITION SECONDS: until the log's events `ev` satisfy the condition.
wait_log() {
  local deadline=$((SECONDS + $2))
  while ((SECONDS < deadline)); do
    "$PY" -c "import json,sys; ev=[json.loads(l) for l in open('$log') if l.strip()]; sys.exit(0 if ($1) else 1)" \
      2>/dev/null && return 0
    sleep 0.3
  done
  show
  fail "the log never showed: $1"
}

# 1. A stream, 10 Hz for 10 s: forward 0.15 m/s (0.94 m per 6.28 s period).
pub '{"linear":{"x":0.15}}' --count 100 --rate 10
wait_log "any(e['event']=='period' for e in ev)" 30
# 2. Bad commands, each rejected and counted.
pub '{"linear":{"x":"nan"}}' --count 3 --rate 20
pub '{"linear":{"x":50}}' --count 2 --rate 20
"$STALE_TWIST" --age 2 --count 4 --wait-readers 1 || fail "stale writer"
# 3. A publisher that dies mid-stream: the deadman stops the eel.
"$ANGUILLA" publish eel/cmd_vel '{"angular":{"z":0.05}}' --count 100000 --rate 10 --wait-readers 1 \
  --timeout 60 >/dev/null 2>&1 &
turner=$!
wait_log "any(e['event']=='command' and e['command']=='cmd_vel' and e['requested'][2]==0.05 for e in ev)" 60
sleep 2
kill -KILL "$turner"
wait "$turner" 2>/dev/null || true
wait_log "[e for e in ev if e['event']=='command' and e['command']=='deadman' and e['t'] > max([c['t'] for c in ev if c['event']=='command' and c['command']=='cmd_vel' and c['requested'][2]==0.05] or [1e9])]" 30
sleep 2  # joints held, body gliding
"$ANGUILLA" echo eel/mission/status --json -n 1 --timeout 20 >"$work/status.json" || fail "no mission status"
kill -TERM "$eel"
wait "$eel" || { show; fail "teleop exited with $?"; }

"$PY" - "$log" "$work/status.json" <<'PYEOF' || { show; fail "teleop over DDS"; }
import json, math, sys
ev = [json.loads(l) for l in open(sys.argv[1])]
status = json.loads(open(sys.argv[2]).read().splitlines()[0])
assert status["mission"] == "teleop", status
cmds = [e for e in ev if e["event"] == "command"]
fw = [e for e in cmds if e["command"] == "cmd_vel" and e["requested"][0] == 0.15]
assert 90 <= len(fw) <= 100, f"{len(fw)} forward samples accepted of 100"
assert all(e["source"] == "dds" and abs(e["per_period"][0] - 0.15 * 2 * math.pi) < 1e-9 for e in fw), fw[0]
# The eel followed: the truth moved towards the head while the stream ran.
states = [e for e in ev if e["event"] == "state"]
periods = [e for e in ev if e["event"] == "period"]
at = lambda t: min(states, key=lambda s: abs(s["t"] - t))
a, b = at(periods[0]["t"])["truth"], at(fw[-1]["t"] + 0.5)["truth"]
moved = -(b[0] - a[0]) * math.cos(a[2]) - (b[1] - a[1]) * math.sin(a[2])
assert moved > 0.3, f"moved {moved:.3f} m towards the head"
# Rejections, exact (reliable topic).
end = [e for e in ev if e["event"] == "teleop"][-1]
cv = [n for n in end["inbound"] if n["topic"] == "rt/eel/cmd_vel"][0]
assert cv["rejected"] == {"not_finite": 3, "out_of_range": 2, "stale": 4}, cv
assert not any(e["command"] == "cmd_vel" and (e["requested"][0] in (50,) or e["requested"][0] != e["requested"][0]) for e in cmds if "requested" in e)
# The dead publisher: a deadman stop after its last sample, then the joints held.
turns = [e for e in cmds if e["command"] == "cmd_vel" and e["requested"][2] == 0.05]
dead = [e for e in cmds if e["command"] == "deadman" and e["t"] > turns[-1]["t"]]
assert dead, "no deadman stop after the publisher died"
lag = dead[0]["t"] - turns[-1]["t"]
assert 0.5 <= lag < 3.0, f"deadman {lag:.2f} s after the last sample"
assert "deadman: no dds command for 0.5 s" in dead[0]["reason"], dead[0]
held = [s for s in states if s["t"] > dead[0]["t"] + 0.6]
assert len(held) >= 10, f"{len(held)} state lines after the deadman stop"
spread = max(max(abs(s["setpoints"][j] - held[0]["setpoints"][j]) for s in held) for j in range(4))
assert spread < 1e-9, f"setpoints moved {spread} rad after the deadman stop"
print(f"ok: followed the stream ({moved:.2f} m), rejected {cv['rejected']}, deadman {lag:.2f} s "
      f"after the publisher died, joints held")
PYEOF
echo "PASS"
