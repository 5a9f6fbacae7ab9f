#!/usr/bin/env bash
# The four example missions swum on the simulated eel (`anguilla run --sim --fast`, no cache):
# each completes (exit 0: every motion ended within its tolerance of its target, judged on the
# simulated truth), every step in its run log succeeded, and the closed figures (square,
# figure eight) end near where they started.
# Usage: examples_swim_test.sh ANGUILLA MISSIONS_DIR
set -uo pipefail
anguilla=$1
missions=$2
PY=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
for m in square figure_eight slalom lawnmower; do
  log="$work/$m.jsonl"
  if ! "$anguilla" run --sim --fast --no-dds --no-cache --quiet "$missions/$m.lua" --log "$log" \
    >"$work/$m.out" 2>"$work/$m.err"; then
    echo "FAIL: $m did not complete:"; tail -3 "$work/$m.err"
    failures=$((failures + 1))
    continue
  fi
  "$PY" - "$log" "$m" <<'PYEOF' || failures=$((failures + 1))
import json, math, sys
ev = [json.loads(l) for l in open(sys.argv[1])]
name = sys.argv[2]
ends = [e for e in ev if e["event"] == "step_end"]
bad = [e for e in ends if e["outcome"] != "succeeded"]
assert ends and not bad, f"{name}: {len(bad)} of {len(ends)} steps did not succeed: {bad[:1]}"
worst = max(e["position_error"] for e in ends)
assert worst <= 0.5, f"{name}: a step missed by {worst:.3f} m"
states = [e for e in ev if e["event"] == "state" and "truth" in e]
a, b = states[0]["truth"], states[-1]["truth"]
back = math.hypot(b[0] - a[0], b[1] - a[1])
if name in ("square", "figure_eight"):
    assert back < 1.0, f"{name}: ended {back:.2f} m from its start"
print(f"ok: {name}: {len(ends)} steps succeeded on the truth, largest miss {worst:.2f} m, "
      f"ended {back:.2f} m from the start")
PYEOF
done
[[ $failures -eq 0 ]]
