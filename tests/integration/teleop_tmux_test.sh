#!/usr/bin/env bash
# `anguilla teleop --sim` in a real terminal: tmux runs it, send-keys drives it.
#  1. W held (repeated) swims the eel forward: the captured pane shows the command and the
#     pose; the run log's simulated truth moved towards the head. Space stops at once: the
#     joint setpoints are constant from then on while the body glides to rest. A resize to a
#     too-small window says so; back to full size the screen returns. Esc quits (exit 0).
#  2. A killed tmux session (SIGHUP) stops the eel and quick-stops every drive.
#  3. A drive fault (--fault fault:2@5) shows STOPPED on the safety line with its reason; keys
#     do not move the eel then; R (the operator's recovery) brings it back to OK and W swims.
# No DDS (--no-dds). Waits are on conditions with generous timeouts (busy 2-core machines).
# Usage: teleop_tmux_test.sh ANGUILLA
set -euo pipefail
ANGUILLA=${1:?usage: teleop_tmux_test.sh ANGUILLA}
PY=/usr/bin/python3
work=$(mktemp -d)
sock="$work/tmux.sock"
tm() { tmux -S "$sock" -f /dev/null "$@"; }
trap 'tm kill-server 2>/dev/null || true; rm -rf "$work"' EXIT
fail() {
  echo "FAIL: $*" >&2
  [[ -f "$work/pane.txt" ]] && { echo "--- last pane:" >&2; cat "$work/pane.txt" >&2; }
  for f in "$work"/err*.txt; do [[ -s "$f" ]] && { echo "--- $f:" >&2; tail -20 "$f" >&2; }; done
  for f in "$work"/*.jsonl; do
    echo "--- faults and step ends in $f:" >&2
    grep -E '"event":"(fault|step_end|summary|teleop)"' "$f" >&2 || true
  done
  exit 1
}
command -v tmux >/dev/null || fail "tmux is not installed (scripts/setup installs it)"

# A key deadman longer than any pause of a loaded machine between two send-keys.
printf 'teleop:\n  key_deadman_s: 4.0\n' >"$work/robot.yaml"

pane() { tm capture-pane -p -t t >"$work/pane.txt" 2>/dev/null || true; }
# wait_pane REGEX SECONDS: until the pane shows REGEX.
wait_pane() {
  local deadline=$((SECONDS + $2))
  while ((SECONDS < deadline)); do
    pane
    grep -Eq "$1" "$work/pane.txt" && return 0
    sleep 0.3
  done
  fail "the pane never showed /$1/ within $2 s"
}
# hold KEY SECONDS: the key repeated every 0.25 s (a held key).
hold() {
  local end=$((SECONDS + $2))
  while ((SECONDS < end)); do
    tm send-keys -t t "$1"
    sleep 0.25
  done
}
# log_holds NAME PYEXPR: PYEXPR (Python, over `ev`, the run log's events so far) is true.
log_holds() {
  "$PY" - "$work/$1.jsonl" "$2" <<'PYEOF'
import json, sys
ev = []
for line in open(sys.argv[1]):
    try:
        ev.append(json.loads(line))
    except ValueError:
        pass  # a line being written
sys.exit(0 if eval(sys.argv[2]) else 1)
PYEOF
}
# hold_until KEY NAME PYEXPR SECONDS: the key held (repeated every 0.25 s) until the run log of
# NAME shows PYEXPR: the condition, not a fixed time a loaded host may not give.
hold_until() {
  local deadline=$((SECONDS + $4))
  until log_holds "$2" "$3"; do
    ((SECONDS < deadline)) || fail "holding $1 for $4 s never gave: $3"
    tm send-keys -t t "$1"
    sleep 0.25
  done
}
# wait_log NAME PYEXPR SECONDS: until the run log of NAME shows PYEXPR.
wait_log() {
  local deadline=$((SECONDS + $3))
  until log_holds "$1" "$2"; do
    ((SECONDS < deadline)) || fail "the run log of $1 never showed within $3 s: $2"
    sleep 0.3
  done
}
start() {  # start NAME [OPTION...]: teleop in a fresh 100x30 tmux session, pid in $work/NAME.pid
  local name=$1
  shift
  tm new-session -d -s t -x 100 -y 30 \
    "echo \$\$ >'$work/$name.pid'; exec '$ANGUILLA' teleop --sim --fast --no-dds --no-cache \
       --config '$work/robot.yaml' --log '$work/$name.jsonl' $* 2>'$work/err_$name.txt'"
  wait_pane "teleop has control" 90
}
wait_exit() {  # wait_exit NAME SECONDS: the teleop process has ended and its log is complete
  local pid deadline=$((SECONDS + $2))
  pid=$(cat "$work/$1.pid")
  while kill -0 "$pid" 2>/dev/null; do
    ((SECONDS < deadline)) || fail "teleop ($1) still running after $2 s"
    sleep 0.3
  done
  grep -q '"event":"summary"' "$work/$1.jsonl" || fail "teleop ($1) ended without a summary"
}

# --- 1: forward, space, resize, Esc ------------------------------------------------------
start one
# More than one gait period (6.3 s) after the first solve, and 20 key commands.
fw_keys='sum(1 for e in ev if e["event"] == "command" and e["command"] == "forward" and e["source"] == "keys")'
drive_periods='sum(1 for e in ev if e["event"] == "period" and e["primitive"] == "drive")'
hold_until w one "$drive_periods >= 2 and $fw_keys >= 20" 120
pane
grep -Eq "command  keys  forward \+0\.[0-9]+ m/s" "$work/pane.txt" || fail "pane shows no forward command"
grep -Eq "gait     drive from (solved|cache|fallback|wave)" "$work/pane.txt" || fail "pane shows no drive gait"
tm send-keys -t t Space
wait_pane "stopped: space" 30
grep -Eq "command  keys  forward \+0\.000" "$work/pane.txt" || fail "pane still shows a command after space"
# The body glides while the joints are held: 3 s of it (run time) in the log.
wait_log one '[e["t"] for e in ev if e["event"] == "state"][-1] > [e["t"] for e in ev if e["event"] == "command" and e.get("reason") == "space"][0] + 3.0' 60
tm resize-window -t t -x 50 -y 12
wait_pane "terminal too small: 50x12" 30
tm resize-window -t t -x 100 -y 30
wait_pane "teleop has control" 30
tm send-keys -t t Escape
wait_exit one 60
echo "ok: forward on W, stop on space, too-small notice on resize, Esc quits"

"$PY" - "$work/one.jsonl" <<'PYEOF' || fail "run log 1"
import json, math, sys
ev = [json.loads(l) for l in open(sys.argv[1])]
cmds = [e for e in ev if e["event"] == "command"]
fw = [e for e in cmds if e["command"] == "forward" and e["source"] == "keys"]
stops = [e for e in cmds if e["command"] == "stop" and e.get("reason") == "space"]
assert len(fw) >= 20, f"{len(fw)} forward key commands"
assert all(e["per_period"][0] > 0.3 and e["per_period"][1] == 0 and e["per_period"][2] == 0 for e in fw), fw[0]
assert len(stops) == 1, stops
t_stop = stops[0]["t"]
periods = [e for e in ev if e["event"] == "period"]
assert periods and all(e["primitive"] == "drive" for e in periods), periods
states = [e for e in ev if e["event"] == "state"]
t_go = periods[0]["t"]
at = lambda t: min(states, key=lambda s: abs(s["t"] - t))
a, b = at(t_go)["truth"], at(t_stop)["truth"]
# Forward = towards the head = -x of the middle link's frame at the start.
head = (-math.cos(a[2]), -math.sin(a[2]))
moved = (b[0] - a[0]) * head[0] + (b[1] - a[1]) * head[1]
side = abs(-(b[0] - a[0]) * head[1] + (b[1] - a[1]) * head[0])
assert moved > 0.3, f"moved {moved:.3f} m towards the head"
assert side < moved, f"sideways {side:.3f} m > forward {moved:.3f} m"
# Space: the setpoints are constant from 0.6 s after the stop (the 0.5 s velocity blend).
held = [s for s in states if s["t"] > t_stop + 0.6]
assert len(held) >= 20, f"{len(held)} state lines after the stop"
spread = max(max(abs(s["setpoints"][j] - held[0]["setpoints"][j]) for s in held) for j in range(4))
assert spread < 1e-9, f"setpoints moved {spread} rad after space"
before = [s for s in states if t_stop - 2.0 < s["t"] < t_stop]
moving = max(max(abs(s["setpoints"][j] - before[0]["setpoints"][j]) for s in before) for j in range(4))
assert moving > 0.05, f"setpoints were not moving before space ({moving})"
# The body glides: it still moved after the stop, and less in the last second than the first.
c = at(t_stop + 1.0)["truth"]
d, e2 = at(held[-1]["t"] - 1.0)["truth"], held[-1]["truth"]
glide_first = math.hypot(c[0] - b[0], c[1] - b[1])
glide_last = math.hypot(e2[0] - d[0], e2[1] - d[1])
assert glide_first > 1e-3 and glide_last < glide_first, (glide_first, glide_last)
steps = [e for e in ev if e["event"] == "step_end"]
assert steps[-1]["outcome"] == "aborted" and steps[-1]["reason"] == "stopped: space", steps[-1]
summary = [e for e in ev if e["event"] == "summary"][-1]
assert summary["outcome"] == "succeeded", summary
print(f"ok: truth moved {moved:.2f} m forward ({side:.2f} m sideways), joints held after space, "
      f"glide {glide_first:.3f} m then {glide_last:.4f} m per second")
PYEOF

# --- 2: SIGHUP ---------------------------------------------------------------------------
start two
hold w 4
tm kill-session -t t  # SIGHUP to the pane's process
wait_exit two 60
"$PY" - "$work/two.jsonl" <<'PYEOF' || fail "run log 2"
import json, sys
ev = [json.loads(l) for l in open(sys.argv[1])]
stops = [e for e in ev if e["event"] == "command" and e["command"] == "stop"]
assert stops and ("SIGHUP" in stops[-1]["reason"] or "closed" in stops[-1]["reason"]), stops
faults = [e for e in ev if e["event"] == "fault"]
assert faults and "quick stop" in faults[-1]["reason"], faults
end = [e for e in ev if e["event"] == "teleop"][-1]
assert end["drives"] == ["quick stop active"] * 4, end["drives"]
t_stop = stops[-1]["t"]
held = [s for s in ev if s["event"] == "state" and s["t"] > t_stop + 0.6]
assert held, "no state after the stop"
spread = max(max(abs(s["setpoints"][j] - held[0]["setpoints"][j]) for s in held) for j in range(4))
assert spread < 1e-9, f"setpoints moved {spread} rad after the hang-up"
print(f"ok: SIGHUP: {stops[-1]['reason']}; every drive in quick stop, setpoints held")
PYEOF

# --- 3: a fault, STOPPED on screen, R recovers --------------------------------------------
start three --fault fault:2@5
wait_pane "safety   STOPPED" 60
grep -q "EMCY 0x2310" "$work/pane.txt" || fail "the safety line does not name the fault"
grep -q "R: recover" "$work/pane.txt" || fail "the safety line does not say how to recover"
hold w 2  # refused while stopped
wait_pane "safety   STOPPED" 30
tm send-keys -t t r
wait_pane "safety   OK" 60
# Two drive periods after the recovery.
after_ok='[e for e in ev if e["event"] == "safety" and e["state"] == "OK" and e["recoveries"] == 1]'
hold_until w three "$after_ok and sum(1 for e in ev if e['event'] == 'period' and e['primitive'] == 'drive' and e['t'] > $after_ok[0]['t']) >= 2" 120
tm send-keys -t t Escape
wait_exit three 60
"$PY" - "$work/three.jsonl" <<'PYEOF' || fail "run log 3"
import json, math, sys
ev = [json.loads(l) for l in open(sys.argv[1])]
story = [(e["t"], e["state"]) for e in ev if e["event"] == "safety"]
assert [s for _, s in story][:2] == ["OK", "STOPPED"] and story[-1][1] == "OK", story
t_ok = story[-1][0]
rec = [e for e in ev if e["event"] == "safety" and e["state"] == "OK" and e["recoveries"] == 1]
assert rec, story
t_stop = [t for t, s in story if s == "STOPPED"][0]
states = [e for e in ev if e["event"] == "state"]
during = [s for s in states if t_stop + 1.0 < s["t"] < t_ok]
assert during, "no state lines while stopped"
still = max(math.hypot(s["truth"][0] - during[0]["truth"][0], s["truth"][1] - during[0]["truth"][1]) for s in during)
after = [s for s in states if s["t"] > t_ok]
moved = math.hypot(after[-1]["truth"][0] - after[0]["truth"][0], after[-1]["truth"][1] - after[0]["truth"][1])
assert moved > 0.2, f"moved {moved:.3f} m after R"
print(f"ok: STOPPED on the fault (drifted {still:.3f} m while stopped), R recovered, then swam {moved:.2f} m")
PYEOF
echo "PASS"
