#!/usr/bin/env bash
# `anguilla teleop --mission` in a real terminal (tmux): while the mission runs, keys are
# refused and the screen says so; P pauses it and teleop drives (a drive step takes over from
# the paused mission step); P again hands the eel back (the drive step is stopped, the mission
# goes on) and the mission completes; then teleop has control again. Real time (a mission's
# waits run the stepped simulation themselves, so --mission excludes --fast): if the host
# starves the real-time simulation (a drive silent for 0.5 s, 50 late cycles in a row) the test
# is skipped (exit 77),
# any other fault fails it. No DDS. Usage: teleop_mission_tmux_test.sh ANGUILLA
set -euo pipefail
ANGUILLA=${1:?usage: teleop_mission_tmux_test.sh ANGUILLA}
PY=/usr/bin/python3
work=$(mktemp -d)
sock="$work/tmux.sock"
tm() { tmux -S "$sock" -f /dev/null "$@"; }
trap 'tm kill-server 2>/dev/null || true; rm -rf "$work"' EXIT
starved() { grep -Eq '"event":"fault".*(silent: no feedback|missed its deadline)' "$work/log.jsonl" 2>/dev/null; }
fail() {
  if starved; then echo "SKIP: the host starved the real-time simulation: $(grep '"event":"fault"' "$work/log.jsonl")"; exit 77; fi
  echo "FAIL: $*" >&2
  [[ -f "$work/pane.txt" ]] && cat "$work/pane.txt" >&2
  tail -5 "$work/err.txt" >&2 || true
  grep -E '"event":"(fault|step_end|mission_end|teleop|summary)"' "$work/log.jsonl" >&2 || true
  exit 1
}
pane() { tm capture-pane -p -t t >"$work/pane.txt" 2>/dev/null || true; }
wait_pane() {
  local deadline=$((SECONDS + $2))
  while ((SECONDS < deadline)); do
    pane
    grep -Eq "$1" "$work/pane.txt" && return 0
    starved && fail "starved"
    sleep 0.3
  done
  fail "the pane never showed /$1/ within $2 s"
}
# Supervision margins for a shared host: this tests the hand-over, not real-time performance.
# A key deadman longer than any pause of a loaded machine between two send-keys.
printf 'control:\n  feedback_timeout_s: 0.5\nsupervisor:\n  deadline_miss_streak: 50\nteleop:\n  key_deadman_s: 4.0\n' >"$work/robot.yaml"
cat >"$work/m.lua" <<'LUA'
-- A long hold (the operator pauses it and drives), then a short forward.
eel.hold{seconds = 40}  -- long enough for P to come while it runs, on any host
eel.forward{distance = 0.5, periods = 2}  -- two: the second corrects the first's model error
LUA
tm new-session -d -s t -x 100 -y 30 \
  "echo \$\$ >'$work/pid'; exec '$ANGUILLA' teleop --sim --no-dds --no-cache --config '$work/robot.yaml' --mission '$work/m.lua' \
     --log '$work/log.jsonl' 2>'$work/err.txt'"
wait_pane "MISSION RUNNING: teleop refused \(mission m.lua running; P pauses it\)" 90
tm send-keys -t t w  # refused
tm send-keys -t t p
wait_pane "control  teleop has control" 30
grep -q "executor paused" "$work/pane.txt" || fail "the executor is not paused"
# W held until the screen shows a drive gait (bounded), not for a fixed time.
deadline=$((SECONDS + 90))
until pane; grep -Eq "gait     drive from" "$work/pane.txt"; do
  ((SECONDS < deadline)) || fail "holding W for 90 s never showed a drive gait"
  starved && fail "starved"
  tm send-keys -t t w
  sleep 0.25
done
tm send-keys -t t p
wait_pane "MISSION RUNNING" 30
wait_pane "teleop has control" 120  # the mission completed
tm send-keys -t t Escape
pid=$(cat "$work/pid")
for _ in $(seq 200); do kill -0 "$pid" 2>/dev/null || break; sleep 0.3; done
! kill -0 "$pid" 2>/dev/null || fail "teleop did not quit"
"$PY" - "$work/log.jsonl" <<'PYEOF' || fail "run log"
import json, sys
ev = [json.loads(l) for l in open(sys.argv[1])]
faults = [e for e in ev if e["event"] == "fault"]
assert not faults, faults
ends = [e for e in ev if e["event"] == "step_end"]
labels = [(e["label"], e["outcome"], e["reason"]) for e in ends]
drive = [e for e in ends if e["primitive"] == "drive"]
hold = [e for e in ends if e["label"].startswith("hold")]
fw = [e for e in ends if e["label"].startswith("forward")]
assert len(drive) == 1 and drive[0]["reason"] == "stopped: the paused step resumed", labels
assert drive[0]["periods"] >= 1, drive
assert hold and hold[0]["outcome"] == "succeeded" and hold[0]["t"] >= drive[0]["t"], labels
assert fw and fw[0]["outcome"] == "succeeded" and fw[0]["t"] > hold[0]["t"], labels
periods = [e for e in ev if e["event"] == "period"]
assert any(p["primitive"] == "drive" for p in periods), "no drive period"
m = [e for e in ev if e["event"] == "mission_end"][-1]
assert m["status"] == "completed", m
t = [e for e in ev if e["event"] == "teleop"][-1]
assert t["refused"] >= 1, t
cmds = [e for e in ev if e["event"] == "command" and e["command"] == "forward"]
assert cmds and all(c["t"] > 0 for c in cmds)
print(f"ok: refused while running, drove {drive[0]['periods']} periods while paused, handed back, "
      f"mission completed; {len(cmds)} forward key commands accepted, {t['refused']} refused")
PYEOF
echo PASS
