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
for k in ("alpha", "harmonics", "period", "z0", "zT", "integrator", "steps_per_period"):
    assert k in w, k
assert w["integrator"] == "rk8" and w["steps_per_period"] == 96, w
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
# What simulate reports is the exact solution to 1e-7: the adaptive reference agrees.
"$anguilla" gait simulate "$tmp/turn.json" --adaptive --json > "$tmp/exact.json"
$py - "$tmp/sim.json" "$tmp/exact.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); e = json.load(open(sys.argv[2]))
assert s["integrator"] == "rk8" and e["integrator"] == "adaptive"
assert max(abs(a - b) for a, b in zip(s["zT"], e["zT"])) < 1e-7, (s["zT"], e["zT"])
PY
"$anguilla" gait simulate "$tmp/turn.json" --trajectory --json > "$tmp/traj.json"
$py -c "import json,sys; g=json.load(open(sys.argv[2])); t=json.load(open(sys.argv[1]))['trajectory']; assert g['integrator']=='rk8' and g['steps_per_period']==96 and len(t)==97 and len(t[0])==11" "$tmp/traj.json" "$tmp/turn.json"

# Unreachable target: exit 3, a clear message, and the best gait still written.
set +e
"$anguilla" gait solve --primitive forward --distance 80 --time-limit 2 -o "$tmp/far.json" > /dev/null 2> "$tmp/far.err"
rc=$?
set -e
[[ $rc -eq 3 ]] || fail "unreachable target exit code $rc, expected 3"
grep -q "target not reached" "$tmp/far.err" || fail "no clear message: $(cat "$tmp/far.err")"
$py -c "import json,sys; g=json.load(open(sys.argv[1])); assert g['success'] is False" "$tmp/far.json"

# A solve that runs past a second shows progress on stderr (checked whenever it did run that
# long: the file records its time).
set +e
"$anguilla" gait solve --primitive forward --distance 80 --periods 8 --time-limit 6 -o "$tmp/slow.json" > /dev/null 2> "$tmp/slow.err"
set -e
slow_s=$($py -c "import json,sys; print(json.load(open(sys.argv[1]))['solve_time_s'])" "$tmp/slow.json")
if $py -c "import sys; sys.exit(0 if float(sys.argv[1]) > 1.5 else 1)" "$slow_s"; then
  grep -q "^gait solve \[ *[0-9.]* s\] " "$tmp/slow.err" || fail "a ${slow_s} s solve printed no progress: $(cat "$tmp/slow.err")"
else
  echo "note: the slow solve took only ${slow_s} s here; progress not checked"
fi

# A solve cut by its work budget keeps the progress it made: the best gait so far, not the
# start (J and terminal error of the wave: 1.09); and it says so. (A budget of work, not of
# time: the same cut on any host. The time limit inside an evaluation is basis_solver_test's.)
set +e
"$anguilla" gait solve --primitive forward --distance 1 --max-jacobians 6 --json \
  > "$tmp/cut.json" 2> /dev/null
set -e
$py -c "import json,sys; g=json.load(open(sys.argv[1])); assert not g['success'] and g['terminal_error'] < 0.5 and 'work budget of 6 Jacobians hit' in g['message'], (g['terminal_error'], g['message'])" "$tmp/cut.json" \
  || fail "a solve cut by its work budget lost its progress: $(head -c 600 "$tmp/cut.json")"

# Bad input names the offending value.
set +e
"$anguilla" gait solve --primitive forward --distance nan > /dev/null 2> "$tmp/nan.err"; rc_nan=$?
"$anguilla" gait solve --primitive turn --distance 1 > /dev/null 2> "$tmp/turnd.err"; rc_turn=$?
"$anguilla" gait solve --primitive forward --distance 1 --z0 '[0,0,"a"]' > /dev/null 2> "$tmp/z0.err"; rc_z0=$?
echo '{"alpha": [1, 2' > "$tmp/broken.json"
"$anguilla" gait simulate "$tmp/broken.json" > /dev/null 2> "$tmp/broken.err"; rc_broken=$?
$py -c "import json,sys; g=json.load(open(sys.argv[1])); g['periods']='x'; json.dump(g, open(sys.argv[2],'w'))" "$tmp/turn.json" "$tmp/badtype.json"
"$anguilla" gait simulate "$tmp/badtype.json" > /dev/null 2> "$tmp/badtype.err"; rc_type=$?
"$anguilla" gait solve --primitive turn --angle 7 > /dev/null 2> "$tmp/bigturn.err"; rc_big=$?
set -e
[[ $rc_type -ne 0 ]] && grep -q "periods" "$tmp/badtype.err" || fail "bad field type: $(cat "$tmp/badtype.err")"
[[ $rc_big -ne 0 ]] && grep -q "split" "$tmp/bigturn.err" || fail "turn beyond pi: $(cat "$tmp/bigturn.err")"
[[ $rc_nan -ne 0 ]] && grep -qi "nan" "$tmp/nan.err" || fail "NaN distance: $(cat "$tmp/nan.err")"
[[ $rc_turn -ne 0 ]] && grep -q "angle" "$tmp/turnd.err" || fail "turn with distance: $(cat "$tmp/turnd.err")"
[[ $rc_z0 -ne 0 ]] && grep -q "z0\[2\]" "$tmp/z0.err" || fail "bad z0: $(cat "$tmp/z0.err")"
[[ $rc_broken -ne 0 ]] && grep -q "broken.json" "$tmp/broken.err" && grep -q "line" "$tmp/broken.err" \
  || fail "broken gait file: $(cat "$tmp/broken.err")"

# gait nominal: a --cpp path that cannot be written fails at once, naming the option and path.
rc_nominal=0
"$anguilla" gait nominal --cpp "$tmp/no/such/dir/table.inc" > /dev/null 2> "$tmp/nominal.err" || rc_nominal=$?
[[ $rc_nominal -ne 0 ]] && grep -q -- "--cpp $tmp/no/such/dir/table.inc" "$tmp/nominal.err" \
  || fail "gait nominal, unwritable --cpp: $(cat "$tmp/nominal.err")"
# An empty --cpp is refused; a run that fails after its solves (here: its report cannot be
# written) leaves the table it would have replaced as it was.
rc_nominal=0
"$anguilla" gait nominal --cpp '' > /dev/null 2> "$tmp/nominal_empty.err" || rc_nominal=$?
[[ $rc_nominal -ne 0 ]] && grep -q -- "--cpp" "$tmp/nominal_empty.err" \
  || fail "gait nominal --cpp '': $(cat "$tmp/nominal_empty.err")"
printf 'the old table\n' > "$tmp/keep.inc"
rc_nominal=0
"$anguilla" gait nominal --cpp "$tmp/keep.inc" > /dev/full 2> "$tmp/nominal_full.err" || rc_nominal=$?
[[ $rc_nominal -ne 0 && "$(cat "$tmp/keep.inc")" == "the old table" ]] \
  || fail "gait nominal, failed run: rc $rc_nominal, table now '$(head -c 80 "$tmp/keep.inc")'"

# gait paper and gait bench: their JSON contracts.
"$anguilla" gait paper --json > "$tmp/paper.json" 2> /dev/null
"$anguilla" gait bench --json --repeats 1 > "$tmp/bench.json"
$py - "$tmp/paper.json" "$tmp/bench.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
rows = {r["wave"]: r for r in p["rows"]}
assert set(rows) == {"forward", "turn (paper, reconstructed)", "turn (runtime)", "parallel"}, rows.keys()
for r in rows.values():
    for k in ("primitive", "wave", "j_wave", "j_opt", "terminal_error", "exact_error",
              "paper_j_wave", "paper_j_opt"):
        assert k in r, k
    assert r["terminal_error"] <= 1e-6 and r["exact_error"] <= 1e-6 and r["j_opt"] < r["j_wave"], r
assert rows["forward"]["paper_j_opt"] == 2.9 and abs(rows["forward"]["j_opt"] - 2.90) < 0.005
assert rows["turn (paper, reconstructed)"]["paper_j_opt"] == 1.4414
assert abs(rows["turn (paper, reconstructed)"]["j_opt"] - 1.4414) < 0.005
assert rows["turn (runtime)"]["primitive"] == "turn" and rows["turn (runtime)"]["paper_j_opt"] is None
assert rows["parallel"]["paper_j_opt"] is None
conv = p["convergence"]
assert {c["harmonics"] for c in conv} == set(range(1, 8))
assert {c["gamma"] for c in conv} == {10.0 ** e for e in range(1, 9)}
for c in conv:
    for k in ("harmonics", "gamma", "j", "terminal_error"):
        assert k in c, k
for k in ("simulate_period_us", "jacobian_us", "forward_solve_ms", "baseline_solve_ms", "speedup",
          "runtime_solve_ms"):
    assert b[k] > 0, k
assert b["forward_exact_error"] <= 1e-6 and b["baseline_exact_error"] > 1e-6, b
# The work counts: the solver integrates fewer Jacobians than the plain method iterates, and
# the pairs' speed-ups bracket nothing wider than themselves.
assert 0 < b["forward_jacobians"] < b["baseline_iterations"], b
assert b["forward_integrations"] > 0 and b["forward_model_integrations"] > 0, b
assert 0 < b["speedup_min"] <= b["speedup_max"], b
assert {(m["integrator"], m["steps"]) for m in b["integrators"]} >= {("rk4", 128), ("rk8", 96)}
for m in b["integrators"] + b["jacobians"]:
    assert m["time_us"] > 0, m
PY

# --help works on every gait subcommand.
for sub in wave solve simulate paper plot bench; do
  "$anguilla" gait $sub --help > /dev/null || fail "gait $sub --help"
done
echo "gait CLI: all checks passed"
