#!/usr/bin/env bash
# DDS mission commands to a Lua mission (`anguilla run mission.lua --sim`, real time): PAUSE
# pauses the mission (rt/eel/mission/status says PAUSED and stays so), RESUME resumes it and
# it completes (exit 0); a second run is aborted by ABORT (its on_abort runs, exit 130).
source "$(dirname "$0")/lib.sh"
# Supervision margins for a loaded host (a real-time simulation in a test).
printf 'control:\n  feedback_timeout_s: 1.0\nsupervisor:\n  deadline_miss_streak: 0\n' >"$work/robot.yaml"
# The hold is long so that PAUSE and ABORT, sent once the status says RUNNING, always arrive
# while it runs, however long the commands take to get through on this host. It costs no time:
# a resumed hold ends at once (the executor's kResume), an aborted one too.
cat >"$work/m.lua" <<'LUA'
mission.on_abort(function(why) log.warn("on_abort ran: " .. why) end)
eel.hold{seconds = 60}
eel.forward{distance = 1.0}
log.info("mission done")
LUA
# status_is STATE: the latest mission status (latched) has state STATE (1 RUNNING, 2 PAUSED).
status_is() {
  local got
  got=$("$ANGUILLA" echo eel/mission/status --json -n 1 --timeout 60 |
    "$PY" -c "import json,sys; print(json.loads(sys.stdin.readline())['state'])") || return 1
  echo "the mission status's state is $got"
  [[ $got == "$1" ]]
}
wait_status() { wait_until 120 "the mission status to be $1" status_is "$1"; }
# command LOG CODE: the mission command CODE, written once the run's reader reported (in its
# run log LOG) that it matched the writer (lib.sh publish_matched): it cannot be lost. PAUSE,
# RESUME and ABORT are idempotent, one sample each is enough.
command() {
  publish_matched "$1" rt/eel/mission/command "{\"command\":$2,\"reason\":\"dds test\"}" \
    --stamp-now >/dev/null || fail "publish command $2"
}

# 1. Pause and resume.
"$ANGUILLA" run --sim --config "$work/robot.yaml" --no-cache --quiet "$work/m.lua" \
  --log "$work/run1.jsonl" >"$work/out.txt" 2>"$work/err.txt" &
run=$!
watch "$run" "anguilla run (the first)"
fail_context() { tail -20 "$work/err.txt"; }
wait_status 1
command "$work/run1.jsonl" 1
wait_status 2
# Stays paused: still PAUSED once 2 s of the robot's own time (its log's state lines, real
# time) went by after it was seen paused; nothing may change it meanwhile, however slow the host.
t_paused=$("$PY" -c "import json; print(max([e['t'] for e in map(json.loads, open('$work/run1.jsonl')) if e['event']=='state'] or [0]))")
wait_until 60 "2 s of the paused run in its log" log_shows "$work/run1.jsonl" \
  "any(e['event']=='state' and e['t'] >= $t_paused + 2 for e in ev)"
status_is 2 >/dev/null || fail "the mission did not stay paused"
echo "ok: PAUSE: the mission status is PAUSED and stays so"
command "$work/run1.jsonl" 2
# The resumed hold ends at once, then one forward period (6.3 s) in real time.
wait_exit "$run" 120 "the resumed mission" || fail "the resumed mission did not complete (exit $?)"
grep -q "mission done" "$work/err.txt" "$work/run1.jsonl" || fail "the mission did not reach its end"
echo "ok: RESUME: the mission went on and completed"

# 2. Abort.
"$ANGUILLA" run --sim --config "$work/robot.yaml" --no-cache --quiet "$work/m.lua" \
  --log "$work/run2.jsonl" >"$work/out2.txt" 2>"$work/err2.txt" &
run=$!
watch "$run" "anguilla run (the second)"
fail_context() { tail -20 "$work/err2.txt"; }
wait_status 1
command "$work/run2.jsonl" 3
rc=0
wait_exit "$run" 120 "the aborted mission" || rc=$?
[[ $rc -ne 0 ]] || fail "an aborted mission exited 0"
grep -q "on_abort ran" "$work/err2.txt" "$work/run2.jsonl" || fail "on_abort did not run"
echo "ok: ABORT: the mission ended (exit $rc) and its on_abort ran"
