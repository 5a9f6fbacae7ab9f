#!/usr/bin/env bash
# A late joiner receives the latest mission status (reliable, transient local, keep last 1):
# dds_eel_peer publishes three statuses through its StatePublisher, 0.2 s apart; a reader
# that joins after all three were written receives exactly one sample, the third.
source "$(dirname "$0")/lib.sh"

s1='{"mission":"square","step":0,"primitive":"forward","progress":0.0,"state":1,"last_error":""}'
s2='{"mission":"square","step":1,"primitive":"turn","progress":0.5,"state":1,"last_error":""}'
s3='{"mission":"square","step":1,"primitive":"turn","progress":0.5,"state":2,"last_error":"paused by operator"}'
"$EEL_PEER" --duration 10 --status "$s1" --status "$s2" --status "$s3" >"$work/peer.out" &
peer=$!
sleep 3  # the three statuses went out at about 0, 0.2 and 0.4 s
# Without --count, echo listens for the whole --timeout and exits 0.
"$ANGUILLA" echo rt/eel/mission/status --json --timeout 3 >"$work/late.recv"
stop_job "$peer"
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
