#!/usr/bin/env bash
# A late joiner receives the latest mission status (reliable, transient local, keep last 1):
# dds_eel_peer publishes three statuses through its StatePublisher, one after another; a reader
# that joins after all three were written receives exactly one sample, the third.
source "$(dirname "$0")/lib.sh"

s1='{"mission":"square","step":0,"primitive":"forward","progress":0.0,"state":1,"last_error":""}'
s2='{"mission":"square","step":1,"primitive":"turn","progress":0.5,"state":1,"last_error":""}'
s3='{"mission":"square","step":1,"primitive":"turn","progress":0.5,"state":2,"last_error":"paused by operator"}'
# The peer runs until stopped (stop_job); it prints {"status_written":k} as its statuses go out.
"$EEL_PEER" --duration 600 --status "$s1" --status "$s2" --status "$s3" >"$work/peer.out" &
peer=$!
watch "$peer" "dds_eel_peer"
wait_until 60 "the peer to write its 3 statuses" grep -q '"status_written":3' "$work/peer.out"
# The late joiner: listens (no --count) until its first sample came, then is stopped. Had the
# writer kept older statuses, they would come first (one reliable writer delivers in order), so
# a first and only sample equal to the third is the check, with no time window to guess.
"$ANGUILLA" echo rt/eel/mission/status --json >"$work/late.recv" 2>"$work/late.err" &
late=$!
watch "$late" "echo rt/eel/mission/status (its stderr: $work/late.err)"
wait_until 60 "the late joiner's first status" grep -q . "$work/late.recv"
stop_job "$late" "echo rt/eel/mission/status"
stop_job "$peer" "dds_eel_peer"
"$PY" - "$work/late.recv" "$s3" <<'PYEOF' || fail "late joiner did not get exactly the latest status"
import json, sys
lines = [l for l in open(sys.argv[1]) if l.strip()]
if len(lines) != 1:
    sys.exit(f"expected exactly 1 status, got {len(lines)}: {lines}")
got = json.loads(lines[0])
want = json.loads(sys.argv[2])
got.pop("header")
if got != want:
    sys.exit(f"got {got}\nwant {want}")
print("ok: late joiner got the latest status only:", lines[0].strip())
PYEOF
