#!/usr/bin/env bash
# A safe stop survives the process (the service's StateDirectory; --state-dir here): a robot
# (anguilla teleop --headless on the simulated eel) that faults is killed with SIGKILL, as a
# crash would end it, and started again over the same state folder, as Restart=on-failure
# would: it comes up STOPPED with the kept reason, and only the operator's `anguilla recover`
# over DDS brings it back to OK. Every wait is on its event, bounded.
source "$(dirname "$0")/lib.sh"
state="$work/state"
kept="$state/eel.safety.json"
"$ANGUILLA" teleop --sim --headless --state-dir "$state" --fault fault:2@1 --log "$work/one.jsonl" \
  >"$work/one.out" 2>"$work/one.err" &
one=$!
watch "$one" "the first robot"
wait_until 120 "the fault's STOPPED in the kept state $kept" grep -q '"state": "STOPPED"' "$kept"
unwatch "$one"
kill -KILL "$one"
wait "$one" 2>/dev/null || true
grep -q "EMCY 0x2310" "$kept" || fail "the kept state has no reason: $(cat "$kept")"
echo "ok: the fault's stop kept in $kept; the robot killed (SIGKILL)"

"$ANGUILLA" teleop --sim --headless --state-dir "$state" --log "$work/two.jsonl" \
  >"$work/two.out" 2>"$work/two.err" &
two=$!
watch "$two" "the restarted robot"
fail_context() { tail -5 "$work/two.err"; }
first_safety='[e for e in ev if e["event"] == "safety"][:1]'
wait_until 120 "the restarted robot's first safety event" log_shows "$work/two.jsonl" "$first_safety"
log_shows "$work/two.jsonl" "$first_safety[0]['state'] == 'STOPPED' and 'kept from before the restart' in ' '.join($first_safety[0]['reasons']) and 'EMCY 0x2310' in ' '.join($first_safety[0]['reasons'])" ||
  fail "the restarted robot did not come up STOPPED with the kept reason: $(grep '"safety"' "$work/two.jsonl" | head -2)"
echo "ok: restarted STOPPED: $(grep -m1 -o 'kept from before the restart[^"]*' "$work/two.jsonl")"
out=$("$ANGUILLA" recover --timeout 120 2>&1) || fail "recover: $out"
grep -q "^recovered" <<<"$out" || fail "recover said: $out"
wait_until 120 "OK in the kept state" grep -q '"state": "OK"' "$kept"
echo "ok: $out; the kept state is OK again"
unwatch "$two"
kill -TERM "$two"
wait_exit "$two" 60 "the restarted robot" || true
