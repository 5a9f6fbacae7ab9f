#!/usr/bin/env bash
# A drive fault mid-mission (anguilla run --fault fault:2@4): the motion fails, the mission ends
# failed with a non-zero exit and a one-line reason, its on_abort handler runs, and the drives
# are left stopped (the measured joint angles do not move after the quick stop).
#   fault_mission_test.sh ANGUILLA
set -euo pipefail
anguilla=$1
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
set +e
"$anguilla" run "$here/fault_mission.lua" --sim --fast --no-dds --quiet --no-cache \
  --fault fault:2@4 --log-rate 1000 --log "$tmp/run.jsonl" --transcript "$tmp/transcript.jsonl" 2>"$tmp/err"
rc=$?
set -e
cat "$tmp/err"
[[ $rc -ne 0 ]] || { echo "FAIL: exit code 0 after a drive fault"; exit 1; }
grep -q "mission failed" "$tmp/err" || { echo "FAIL: no one-line reason"; exit 1; }
/usr/bin/python3 - "$tmp/run.jsonl" "$tmp/transcript.jsonl" <<'PY'
import json, sys
log = [json.loads(l) for l in open(sys.argv[1])]
tr = [json.loads(l) for l in open(sys.argv[2])]
faults = [e for e in log if e["event"] == "fault"]
assert len(faults) == 1, f"expected one fault event, got {faults}"
t_fault = faults[0]["t"]
inj = [e for e in log if e["event"] == "injected"]
assert inj and 0 <= t_fault - inj[0]["t"] <= 0.005 + 1e-9, (inj, t_fault)
handlers = [l for l in tr if l["kind"] == "abort_handler"]
assert handlers and all(h["ok"] for h in handlers), f"on_abort did not run cleanly: {handlers}"
assert any(l["kind"] == "log" and "on_abort ran" in l["message"] for l in tr), "no on_abort log"
ends = [e for e in log if e["event"] == "step_end"]
assert ends and ends[0]["outcome"] == "failed" and "fault" in ends[0]["reason"], ends
after = [e for e in log if e["event"] == "state" and e["t"] > t_fault + 0.02]
assert len(after) >= 2, "no state after the fault"
moved = max(abs(a - b) for s in after for a, b in zip(s["joints"], after[0]["joints"]))
assert moved < 0.01, f"the joints moved {moved} rad after the quick stop"
print(f"fault at {t_fault:.3f} s, quick stop in the same cycle, on_abort ran, joints still "
      f"(moved {moved:.2e} rad)")
PY
echo "PASS"
