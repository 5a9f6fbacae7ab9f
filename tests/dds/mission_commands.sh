#!/usr/bin/env bash
# DDS mission commands to a Lua mission (`anguilla run mission.lua --sim`, real time): PAUSE
# pauses the mission (rt/eel/mission/status says PAUSED and stays so), RESUME resumes it and
# it completes (exit 0); a second run is aborted by ABORT (its on_abort runs, exit 130).
source "$(dirname "$0")/lib.sh"
# Supervision margins for a loaded host (a real-time simulation in a test).
printf 'control:\n  feedback_timeout_s: 1.0\nsupervisor:\n  deadline_miss_streak: 0\n' >"$work/robot.yaml"
cat >"$work/m.lua" <<'LUA'
mission.on_abort(function(why) log.warn("on_abort ran: " .. why) end)
eel.hold{seconds = 3}
eel.forward{distance = 1.0}
log.info("mission done")
LUA
status() {  # the latest mission status state (latched)
  "$ANGUILLA" echo eel/mission/status --json -n 1 --timeout 30 2>/dev/null |
    "$PY" -c "import json,sys; print(json.loads(sys.stdin.readline())['state'])"
}
wait_status() {  # wait_status STATE SECONDS
  local deadline=$((SECONDS + $2)) got=""
  while ((SECONDS < deadline)); do
    got=$(status || true)
    [[ $got == "$1" ]] && return 0
    sleep 0.3
  done
  tail -20 "$work/err.txt" >&2
  fail "mission status never $1 (last: $got)"
}
command() {  # command CODE
  "$ANGUILLA" publish eel/mission/command "{\"command\":$1,\"reason\":\"dds test\"}" --stamp-now \
    --wait-readers 1 --timeout 30 >/dev/null || fail "publish command $1"
}

# 1. Pause and resume.
"$ANGUILLA" run --sim --config "$work/robot.yaml" --no-cache --quiet "$work/m.lua" \
  --log "$work/run1.jsonl" >"$work/out.txt" 2>"$work/err.txt" &
run=$!
wait_status 1 60
command 1
wait_status 2 30
sleep 2
[[ $(status) == 2 ]] || fail "the mission did not stay paused"
echo "ok: PAUSE: the mission status is PAUSED and stays so"
command 2
wait "$run" || { tail -20 "$work/err.txt" >&2; fail "the resumed mission did not complete (exit $?)"; }
grep -q "mission done" "$work/err.txt" "$work/run1.jsonl" || fail "the mission did not reach its end"
echo "ok: RESUME: the mission went on and completed"

# 2. Abort.
"$ANGUILLA" run --sim --config "$work/robot.yaml" --no-cache --quiet "$work/m.lua" \
  --log "$work/run2.jsonl" >"$work/out2.txt" 2>"$work/err2.txt" &
run=$!
wait_status 1 60
command 3
rc=0
wait "$run" || rc=$?
[[ $rc -ne 0 ]] || fail "an aborted mission exited 0"
grep -q "on_abort ran" "$work/err2.txt" "$work/run2.jsonl" || { tail -20 "$work/err2.txt" >&2; fail "on_abort did not run"; }
echo "ok: ABORT: the mission ended (exit $rc) and its on_abort ran"
