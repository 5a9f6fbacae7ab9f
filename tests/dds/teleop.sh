#!/usr/bin/env bash
# DDS teleop from other processes: `anguilla teleop --sim --headless` follows a stream of
# geometry_msgs Twist samples on rt/eel/cmd_vel (`anguilla publish`); NaN, huge and stale
# commands are rejected and counted (exact counts: cmd_vel is reliable and every writer writes
# only once teleop's reader matched it); a publisher that dies mid-stream triggers the deadman
# stop (teleop.deadman_s, 0.5 s) and the joints are held; the mission status says teleop has
# the eel. Every wait is on the event in the run log or on the bus, with a generous bound.
source "$(dirname "$0")/lib.sh"
: "${STALE_TWIST:?}"
log="$work/teleop.jsonl"

"$ANGUILLA" teleop --sim --fast --headless --no-cache --log "$log" >"$work/out.txt" 2>"$work/err.txt" &
eel=$!
watch "$eel" "anguilla teleop"
show() {
  echo "--- stderr:" >&2; tail -30 "$work/err.txt" >&2
  echo "--- faults, step ends and bus events in the log:" >&2
  grep -E '"event":"(fault|step_end|summary|teleop|bus)"' "$log" >&2 || true
}
fail_context() { show; }
# pub ARGS...: `anguilla publish rt/eel/cmd_vel ARGS...`, writing once teleop's reader reported
# (in its run log) that it matched the writer (lib.sh publish_matched): none of it is lost.
pub() { publish_matched "$log" rt/eel/cmd_vel "$@" >/dev/null; }
# wait_log SECONDS PY_CONDITION: until the log's events `ev` satisfy the condition.
wait_log() { wait_until "$1" "the log to show: $2" log_shows "$log" "$2"; }

# 1. A stream, 10 Hz for 10 s: forward 0.15 m/s (0.94 m per 6.28 s period).
pub '{"linear":{"x":0.15}}' --count 100 --rate 10
wait_log 60 "any(e['event']=='period' for e in ev)"
# 2. Bad commands, each rejected and counted.
pub '{"linear":{"x":"nan"}}' --count 3 --rate 20
pub '{"linear":{"x":50}}' --count 2 --rate 20
write_matched "$log" rt/eel/cmd_vel "$STALE_TWIST" --age 2 --count 4 --wait-readers 1 ||
  fail "stale writer"
# 3. A publisher that dies mid-stream: the deadman stops the eel. It streams until killed (any
# of its first samples lost before the reader matched it do not matter here).
"$ANGUILLA" publish eel/cmd_vel '{"angular":{"z":0.05}}' --count 100000 --rate 10 --wait-readers 1 \
  --settle 0 --timeout 120 >/dev/null 2>"$work/turner.err" &
turner=$!
watch "$turner" "the turning publisher (its stderr: $work/turner.err)"
turns="[e['t'] for e in ev if e['event']=='command' and e['command']=='cmd_vel' and e['requested'][2]==0.05]"
# Mid-stream: 20 of its samples taken (2 s of the stream), then killed at once.
wait_log 120 "len($turns) >= 20"
unwatch "$turner"
kill -KILL "$turner" 2>/dev/null || fail "the turning publisher ended by itself: $(cat "$work/turner.err")"
wait "$turner" 2>/dev/null || true
deadman_t="[e['t'] for e in ev if e['event']=='command' and e['command']=='deadman' and e['t'] > max($turns)]"
wait_log 60 "$deadman_t"
# Joints held, body gliding: 10 state lines (1 s of robot time at --log-rate 10) after the stop
# has settled (0.6 s).
wait_log 60 "sum(1 for e in ev if e['event']=='state' and e['t'] > min($deadman_t) + 0.6) >= 10"
"$ANGUILLA" echo eel/mission/status --json -n 1 --timeout 60 >"$work/status.json" || fail "no mission status"
kill -TERM "$eel"
wait_exit "$eel" 60 "anguilla teleop (after SIGTERM)" || fail "teleop exited with $?"

"$PY" - "$log" "$work/status.json" <<'PYEOF' || fail "teleop over DDS"
import json, math, sys
ev = [json.loads(l) for l in open(sys.argv[1])]
status = json.loads(open(sys.argv[2]).read().splitlines()[0])
assert status["mission"] == "teleop", status
cmds = [e for e in ev if e["event"] == "command"]
fw = [e for e in cmds if e["command"] == "cmd_vel" and e["requested"][0] == 0.15]
# Exact: a reliable topic, written only once teleop's reader had matched the writer.
assert len(fw) == 100, f"{len(fw)} forward samples accepted of 100"
assert all(e["source"] == "dds" and abs(e["per_period"][0] - 0.15 * 2 * math.pi) < 1e-9 for e in fw), fw[0]
# The eel followed: the truth moved towards the head while the stream ran.
states = [e for e in ev if e["event"] == "state"]
periods = [e for e in ev if e["event"] == "period"]
at = lambda t: min(states, key=lambda s: abs(s["t"] - t))
a, b = at(periods[0]["t"])["truth"], at(fw[-1]["t"] + 0.5)["truth"]
moved = -(b[0] - a[0]) * math.cos(a[2]) - (b[1] - a[1]) * math.sin(a[2])
assert moved > 0.3, f"moved {moved:.3f} m towards the head"
# Rejections, exact (reliable topic, every writer matched first).
end = [e for e in ev if e["event"] == "teleop"][-1]
cv = [n for n in end["inbound"] if n["topic"] == "rt/eel/cmd_vel"][0]
assert cv["rejected"] == {"not_finite": 3, "out_of_range": 2, "stale": 4}, cv
assert not any(e["command"] == "cmd_vel" and (e["requested"][0] in (50,) or e["requested"][0] != e["requested"][0]) for e in cmds if "requested" in e)
# The dead publisher: a deadman stop after its last sample, then the joints held.
turns = [e for e in cmds if e["command"] == "cmd_vel" and e["requested"][2] == 0.05]
dead = [e for e in cmds if e["command"] == "deadman" and e["t"] > turns[-1]["t"]]
assert dead, "no deadman stop after the publisher died"
# The deadman runs on the wall clock (0.5 s without a command), the log's t is simulated time,
# and --fast paces simulated time to the wall clock only as far as the host keeps up: a stalled
# process gives up the wall time it lost (teleop_command.cpp, paced_offset), so 0.5 s of wall
# time can be any lag of simulated time, and a loaded host can delay the stop by seconds. What
# holds on any host: the stop comes after the last sample (strictly later: simulated time
# advances while the 0.5 s pass), and it is the deadman's, naming its 0.5 s (the time itself is
# tests/unit/teleop/teleop_controller_test.cpp's, on a clock of its own).
lag = dead[0]["t"] - turns[-1]["t"]
assert lag > 0, f"deadman {lag:.2f} s after the last sample"
assert "deadman: no dds command for 0.5 s" in dead[0]["reason"], dead[0]
held = [s for s in states if s["t"] > dead[0]["t"] + 0.6]
assert len(held) >= 10, f"{len(held)} state lines after the deadman stop"
spread = max(max(abs(s["setpoints"][j] - held[0]["setpoints"][j]) for s in held) for j in range(4))
assert spread < 1e-9, f"setpoints moved {spread} rad after the deadman stop"
print(f"ok: followed the stream ({moved:.2f} m), rejected {cv['rejected']}, deadman {lag:.2f} s "
      f"(simulated) after the publisher died, joints held")
PYEOF
echo "PASS"
