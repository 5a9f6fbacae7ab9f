#!/usr/bin/env bash
# End-to-end check of `anguilla gait`: the JSON contracts (field names and shapes), a solve
# written to a gait file and re-simulated independently, and clear failures on bad input.
# Usage: gait_cli_test.sh ANGUILLA_BINARY
set -euo pipefail
anguilla=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
py=/usr/bin/python3
fail() { echo "FAIL: $*" >&2; exit 1; }

# gait wave: {"alpha", "harmonics", "period", "z0", "zT"}, alpha joint-major 4 x 2F.
"$anguilla" gait wave --primitive forward --harmonics 3 --json > "$tmp/wave.json"
$py - "$tmp/wave.json" <<'PY'
import json, math, sys
w = json.load(open(sys.argv[1]))
for k in ("alpha", "harmonics", "period", "z0", "zT"):
    assert k in w, k
assert w["harmonics"] == 3 and len(w["alpha"]) == 4 * 6 and len(w["z0"]) == 10 and len(w["zT"]) == 10
assert abs(sum(a * a for a in w["alpha"]) - 4 * math.pi * (math.pi / 6) ** 2) < 1e-9
assert w["zT"][0] < -1.0, "forward swims towards -x"
PY

# gait solve -> file -> gait simulate reproduces zT and meets the target.
"$anguilla" gait solve --primitive turn --angle 0.7 -o "$tmp/turn.json" > "$tmp/solve.txt"
"$anguilla" gait simulate "$tmp/turn.json" --json > "$tmp/sim.json"
$py - "$tmp/turn.json" "$tmp/sim.json" <<'PY'
import json, sys
g = json.load(open(sys.argv[1])); s = json.load(open(sys.argv[2]))
for k in ("alpha", "harmonics", "period", "z0", "z_target", "zT", "j", "terminal_error"):
    assert k in g, k
assert g["success"] and g["terminal_error"] <= 1e-6
assert abs(s["zT"][2] - 0.7) < 1e-6, s["zT"]
assert max(abs(a - b) for a, b in zip(s["zT"], g["zT"])) < 1e-12
assert abs(g["j"] - sum(a * a for a in g["alpha"])) < 1e-9
PY
"$anguilla" gait simulate "$tmp/turn.json" --trajectory --json > "$tmp/traj.json"
$py -c "import json,sys; t=json.load(open(sys.argv[1]))['trajectory']; assert len(t)==129 and len(t[0])==11" "$tmp/traj.json"

# Unreachable target: exit 3, a clear message, and the best gait still written.
set +e
"$anguilla" gait solve --primitive forward --distance 80 --time-limit 2 -o "$tmp/far.json" > /dev/null 2> "$tmp/far.err"
rc=$?
set -e
[[ $rc -eq 3 ]] || fail "unreachable target exit code $rc, expected 3"
grep -q "target not reached" "$tmp/far.err" || fail "no clear message: $(cat "$tmp/far.err")"
$py -c "import json,sys; g=json.load(open(sys.argv[1])); assert g['success'] is False" "$tmp/far.json"

# Bad input names the offending value.
set +e
"$anguilla" gait solve --primitive forward --distance nan > /dev/null 2> "$tmp/nan.err"; rc_nan=$?
"$anguilla" gait solve --primitive turn --distance 1 > /dev/null 2> "$tmp/turnd.err"; rc_turn=$?
"$anguilla" gait solve --primitive forward --distance 1 --z0 '[0,0,"a"]' > /dev/null 2> "$tmp/z0.err"; rc_z0=$?
echo '{"alpha": [1, 2' > "$tmp/broken.json"
"$anguilla" gait simulate "$tmp/broken.json" > /dev/null 2> "$tmp/broken.err"; rc_broken=$?
set -e
[[ $rc_nan -ne 0 ]] && grep -qi "nan" "$tmp/nan.err" || fail "NaN distance: $(cat "$tmp/nan.err")"
[[ $rc_turn -ne 0 ]] && grep -q "angle" "$tmp/turnd.err" || fail "turn with distance: $(cat "$tmp/turnd.err")"
[[ $rc_z0 -ne 0 ]] && grep -q "z0\[2\]" "$tmp/z0.err" || fail "bad z0: $(cat "$tmp/z0.err")"
[[ $rc_broken -ne 0 ]] && grep -q "broken.json" "$tmp/broken.err" && grep -q "line" "$tmp/broken.err" \
  || fail "broken gait file: $(cat "$tmp/broken.err")"

# --help works on every gait subcommand.
for sub in wave solve simulate paper plot bench; do
  "$anguilla" gait $sub --help > /dev/null || fail "gait $sub --help"
done
echo "gait CLI: all checks passed"
