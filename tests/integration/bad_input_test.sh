#!/usr/bin/env bash
# Every `anguilla` command given bad input, as a careless or hostile user would (issue 10):
# each case must exit non-zero within its time bound, print exactly one line on stderr that
# names the offending value, print no Python traceback and no raw Ceres/glog/Fast DDS log line,
# and leave every file alone (no file other than the one named is written or removed).
# The classes: 1 data loss (gait plot / solve -o), 2 hangs and time limits, 3 nonsense
# accepted silently, 4 false success, 5 unclear messages, 6 output errors ignored,
# 7 `anguilla sim` before its socket, 8 the DDS tools.
# Runs inside tests/dds/in_netns.sh (the DDS cases create participants).
# Usage: bad_input_test.sh ANGUILLA_BINARY
set -uo pipefail
anguilla=$1
py=/usr/bin/python3
here=$(cd "$(dirname "$0")" && pwd)
top=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$top"' EXIT
work=$top/work     # the user's folder: every command runs here
export TMPDIR=$top/tmp  # temporary files must be gone when a command ends
mkdir -p "$work" "$TMPDIR"
cd "$work" || exit 1
unset ANGUILLA_DDS_DOMAIN ROS_DOMAIN_ID
failures=0
cases=0

fail_case() {
  echo "FAIL [$1]: $2" >&2
  failures=$((failures + 1))
}

snapshot() { find "$work" "$TMPDIR" -mindepth 1 -printf '%p %s %T@\n' | sort; }

# run [VAR=value ...] -- ARGS...: runs anguilla ARGS in $work (bounded by `timeout`); sets rc,
# out (stdout), err (stderr) and checks nothing changed in $work or $TMPDIR unless $changes
# names the files that may (space-separated, relative to $work).
run() {
  local env_args=()
  while [[ $# -gt 0 && $1 != -- ]]; do env_args+=("$1"); shift; done
  shift
  local before after
  before=$(snapshot)
  env "${env_args[@]}" timeout "${limit:-60}" "$anguilla" "$@" >"$top/out" 2>"$top/err" <"${stdin:-/dev/null}"
  rc=$?
  out=$(cat "$top/out")
  err=$(cat "$top/err")
  after=$(snapshot)
  if [[ -n "${changes:-}" ]]; then
    local f
    for f in $changes; do
      before=$(grep -v "^$work/$f " <<<"$before")
      after=$(grep -v "^$work/$f " <<<"$after")
    done
  fi
  files_changed=0
  [[ "$before" == "$after" ]] || files_changed=1
  [[ "$files_changed" -eq 0 ]] || diff <(echo "$before") <(echo "$after") >&2
}

# bad 'TEXT' [VAR=value ...] -- ARGS...: the command must fail (exit != 0, not a timeout) with
# one stderr line containing TEXT, nothing on stdout, no library log, no file touched.
# $avoid (optional, an extended regex) must not match the message.
bad() {
  local want=$1 name
  shift
  cases=$((cases + 1))
  name="${*: -6}"
  run "$@"
  local lines
  lines=$(printf '%s\n' "$err" | grep -c '')
  if [[ $rc -eq 0 ]]; then fail_case "$name" "exit 0"; return; fi
  if [[ $rc -eq 124 ]]; then fail_case "$name" "hung (killed after ${limit:-60} s)"; return; fi
  [[ -z "$err" || $lines -ne 1 ]] && { fail_case "$name" "stderr is not one line: $err"; return; }
  [[ "$err" == *"$want"* ]] || fail_case "$name" "message does not name '$want': $err"
  [[ ${#err} -le 400 ]] || fail_case "$name" "message of ${#err} characters"
  [[ -z "${keep_stdout:-}" && -n "$out" ]] && fail_case "$name" "stdout not empty: ${out:0:200}"
  check_clean "$name"
  [[ -n "${avoid:-}" ]] && grep -Eq -- "$avoid" <<<"$err" && fail_case "$name" "message matches '$avoid': $err"
  [[ $files_changed -eq 0 ]] || fail_case "$name" "files written or removed"
}

# No raw library output anywhere: glog lines (E20261215 07:11:28.67 ...), Ceres' own words,
# Fast DDS's "[CATEGORY Error]" lines, Python tracebacks, an unbounded double.
check_clean() {
  local all="$out"$'\n'"$err"
  grep -Eq '^[IWEF][0-9]{8} ' <<<"$all" && fail_case "$1" "glog line: $all"
  grep -q 'Terminating:' <<<"$all" && fail_case "$1" "Ceres log line: $all"
  grep -Eq '\[[A-Z_]+ (Error|Warning)\]' <<<"$all" && fail_case "$1" "Fast DDS log line: $all"
  grep -q 'Traceback' <<<"$all" && fail_case "$1" "Python traceback: $all"
  grep -Eq '[0-9]{40}' <<<"$all" && fail_case "$1" "a number printed in full: $all"
}

# good [VAR=value ...] -- ARGS...: a control case that must succeed (changes as in run).
good() {
  cases=$((cases + 1))
  local name="${*: -6}"
  run "$@"
  [[ $rc -eq 0 ]] || fail_case "$name" "exit $rc: $err"
  check_clean "$name"
  [[ $files_changed -eq 0 ]] || fail_case "$name" "files other than '${changes:-}' written or removed"
}

# A gait file to play with, and variants of it (made outside $work's snapshots).
"$anguilla" gait solve --primitive forward --distance 1 -o "$work/g.json" >/dev/null ||
  { echo "FAIL: cannot make a gait file" >&2; exit 1; }
variant() {  # variant NAME PYTHON-STATEMENT: $work/NAME from g.json after `g[...] = ...`
  "$py" -c "import json; g = json.load(open('$work/g.json')); $2; json.dump(g, open('$work/$1', 'w'))"
}
variant steps1.json "g['steps_per_period'] = 1"
variant steps16.json "g['steps_per_period'] = 16"
variant steps0.json "g['steps_per_period'] = 0"
variant periods0.json "g['periods'] = 0"
variant periods_huge.json "g['periods'] = 1000000000"
variant total.json "g['periods'] = 1000; g['steps_per_period'] = 1000"
variant typo.json "g['peroids'] = 3"
variant alpha_big.json "g['alpha'] = [1e300] * len(g['alpha'])"
variant alpha_fast.json "g['alpha'] = [30.0] * len(g['alpha'])"
variant alpha_short.json "g['alpha'] = g['alpha'][:-1]"
variant alpha_text.json "g['alpha'][3] = 'x' * 70000"
variant period_tiny.json "g['period'] = 1e-300"
variant period_huge.json "g['period'] = 1e300"
variant harmonics0.json "g['harmonics'] = 0"
variant z0_short.json "g['z0'] = g['z0'][:9]"
variant z0_far.json "g['z0'][0] = 1e308"
variant mu_big.json "g['model']['mu_perp'] = 1e308"
variant mu_text.json "g['model']['mu_perp'] = 'x'"
variant links2.json "g['model']['n_links'] = 2"
variant model_typo.json "g['model']['mu_prep'] = 3"
variant wave_short.json "g['wave']['alpha'] = [0.0]"
printf '{"alpha": [1, 2\n' >"$work/broken.json"
sed 's/"period": [^,]*/"period": 1e400/' "$work/g.json" >"$work/period_1e400.json"
grep -q '"period": 1e400' "$work/period_1e400.json" || { echo "FAIL: cannot make period_1e400.json" >&2; exit 1; }
mkdir -p "$work/folder"

echo "== 1. data loss: gait plot and solve -o write exactly the file named"
echo keep >"$work/victim.json"
echo keep >"$work/out.png.json"
changes=victim good -- gait plot g.json -o victim
[[ $(cat "$work/victim.json") == keep ]] || fail_case "plot -o victim" "victim.json changed"
[[ $out == "wrote victim" ]] || fail_case "plot -o victim" "message: $out"
head -c 8 "$work/victim" | od -c | grep -q 'P   N   G' || fail_case "plot -o victim" "victim is no PNG"
changes=out.png good -- gait plot g.json -o out.png
[[ $(cat "$work/out.png.json") == keep ]] || fail_case "plot -o out.png" "out.png.json changed"
bad "is a folder" -- gait plot g.json -o "$work/folder"
bad "is a folder" -- gait plot g.json -o /tmp
bad "''" -- gait plot g.json -o ""
bad "/proc/anguilla.png" -- gait plot g.json -o /proc/anguilla.png
bad "no folder" -- gait plot g.json -o "$work/nowhere/x.png"
mkdir -p "$top/scripts"
printf 'import sys\nraise RuntimeError("matplotlib is broken here")\n' >"$top/scripts/plot_gait.py"
bad "matplotlib is broken here" ANGUILLA_SCRIPTS="$top/scripts" -- gait plot g.json -o p.png
bad "steps1.json" -- gait plot steps1.json -o p.png
bad "''" -- gait solve --distance 1 -o ""
bad "is a folder" -- gait solve --distance 1 -o "$work/folder"
bad "no folder" -- gait solve --distance 1 -o "$work/nowhere/g.json"
bad "/proc/anguilla.json" -- gait solve --distance 1 --time-limit 0.5 -o /proc/anguilla.json
changes=new.json good -- gait solve --distance 1 -o new.json
[[ $out == *"wrote new.json"* ]] || fail_case "solve -o new.json" "message: $out"

# An output that is an input or another output would destroy it: refused before any write.
cp "$work/g.json" "$work/g_copy.json"
ln -s g_copy.json "$work/g_link.json"
bad "--output g_copy.json is the gait file g_copy.json: it would be overwritten" -- gait plot g_copy.json -o g_copy.json
bad "--output ./g_copy.json is the gait file g_link.json" -- gait plot g_link.json -o ./g_copy.json
printf 'eel.hold{seconds = 0.2}\n' >"$work/m.lua"
bad "--transcript m.lua is the mission m.lua" -- run --sim --fast --no-dds m.lua --transcript m.lua
bad "--log m.lua is the mission m.lua" -- run --sim --fast --no-dds m.lua --log m.lua
bad "--plot same.x is --log same.x" -- run --sim --fast --no-dds --do hold:0.1 --log same.x --plot same.x
bad "--transcript t.x is --log t.x" -- run --sim --fast --no-dds m.lua --log t.x --transcript t.x
bad "--log m.lua is --config m.lua" -- run --sim --fast --no-dds --do hold:0.1 --config m.lua --log m.lua
bad "--junit m.lua is the test file m.lua" -- test m.lua --junit m.lua
bad "--transcript m.lua is the mission m.lua" -- teleop --headless --mission m.lua --transcript m.lua
good -- run --sim --fast --no-dds --quiet m.lua --log /dev/null --transcript /dev/null

echo "== 2. hangs and time limits"
limit=20
bad "--periods 1000000000" -- gait solve --distance 1 --periods 1000000000
bad "--periods 10000" -- gait solve --distance 1 --periods 10000 --time-limit 1
bad "--steps 1000000000" -- gait wave --steps 1000000000
bad "--periods 1000000000" -- gait wave --periods 1000000000
bad "--period 1e5" -- gait solve --distance 1 --period 1e5 --time-limit 1
bad "--periods = 1000 x --steps = 1000" -- gait wave --periods 1000 --steps 1000
bad "periods = 1000 x steps_per_period = 1000" -- gait simulate total.json
bad "periods = 1000000000" -- gait simulate periods_huge.json
bad "--repeats 100000" -- gait bench --repeats 100000
# The time limit stops the largest problems the ranges allow (128000 RK4 steps per evaluation,
# F = 64: 512 coefficients) and says so: exit 3, "time limit 0.5 s hit", within timeout's 60 s.
# How soon after the limit is a speed, printed here, not asserted (a loaded or slow host
# stretches it); that the clock is read inside an evaluation is gait_basis_solver_test's.
cases=$((cases + 1))
/usr/bin/time -f '%U %S' -o "$top/cpu" timeout 60 "$anguilla" gait solve --distance 3 \
  --periods 1000 --harmonics 64 --time-limit 0.5 >/dev/null 2>"$top/err"
rc=$?
cpu=$(tail -n 1 "$top/cpu" | awk '{print $1 + $2}')
[[ $rc -eq 3 ]] || fail_case "time limit 0.5" "exit $rc: $(cat "$top/err")"
echo "note: a solve with --time-limit 0.5 on the largest problem used $cpu s of CPU"
grep -q "time limit 0.5 s hit" "$top/err" || fail_case "time limit 0.5" "$(cat "$top/err")"
unset limit

echo "== 3. nonsense accepted silently"
bad "--steps -1" -- gait wave --steps -1
bad "--steps 0" -- gait wave --steps 0
bad "--steps 0" -- gait solve --distance 1 --steps 0
bad "--steps 1.5" -- gait wave --steps 1.5
bad "--steps = 16" -- gait wave --steps 16
bad "--z0 has 0 entries" -- gait solve --distance 1 --z0 '[]'
bad "--z0 has 9 entries" -- gait solve --distance 1 --z0 '[0,0,0,0,0,0,0,0,0]'
bad "--z0[2]" -- gait solve --distance 1 --z0 '[0,0,"a",0,0,0,0,0,0,0]'
bad "--z0[6] = 4" -- gait solve --distance 1 --z0 '[0,0,0,0,0,0,4,0,0,0]'
bad "--z0 [1,2 is not a JSON array" -- gait solve --distance 1 --z0 '[1,2'
bad "--weights has 0 entries" -- gait solve --distance 1 --weights '[]'
bad "--weights[0..5]) is 0" -- gait solve --distance 1 --weights '[0,0,0,0,0,0,0,0,0,0]'
bad "--weights[0..5]) is 0" -- gait solve --distance 1 --weights '[0,0,0,0,0,0,1,1,1,1]'
bad "--weights[1] = -1" -- gait solve --distance 1 --weights '[1,-1,1,0,0,0,0,0,0,0]'
bad "--weights[0] = 10000000" -- gait solve --distance 1 --weights '[1e7,1,1,0,0,0,0,0,0,0]'
bad "--harmonics 0" -- gait wave --harmonics 0
bad "--harmonics 65" -- gait wave --harmonics 65
bad "--period 0" -- gait wave --period 0
bad "--period nan" -- gait wave --period nan
bad "--period 6.28x" -- gait wave --period 6.28x
bad "--period 0x10" -- gait wave --period 0x10
bad "--tolerance 0" -- gait solve --distance 1 --tolerance 0
bad "--time-limit 0" -- gait solve --distance 1 --time-limit 0
bad "--time-limit -1" -- gait solve --distance 1 --time-limit -1
bad "--links 2" -- gait wave --links 2
bad "--links 13" -- gait wave --links 13
bad "--drag cubic is not one of" -- gait wave --drag cubic
bad "--primitive backflip" -- gait wave --primitive backflip
bad "--distance" -- gait solve --primitive forward
bad "--angle" -- gait solve --primitive turn --distance 1
bad "--angle" -- gait solve --primitive forward --distance 1 --angle 1
bad "--target-from-wave" -- gait solve --target-from-wave --distance 1
bad "steps_per_period = 1" -- gait simulate steps1.json
bad "steps_per_period = 16" -- gait simulate steps16.json
bad "steps_per_period = 0" -- gait simulate steps0.json
bad "periods = 0" -- gait simulate periods0.json
bad "unknown field peroids" -- gait simulate typo.json
bad "unknown field model.mu_prep" -- gait simulate model_typo.json
bad "harmonics = 0" -- gait simulate harmonics0.json
bad "alpha has 39 entries" -- gait simulate alpha_short.json
bad "z0 has 9 entries" -- gait simulate z0_short.json
bad "model.n_links = 2" -- gait simulate links2.json
bad "model.mu_perp = \"x\" is not a number" -- gait simulate mu_text.json
bad "wave.alpha has 1 entries" -- gait simulate wave_short.json
bad "broken.json: not valid JSON: parse error at line 2" -- gait simulate broken.json
# A JSON number beyond a double is nlohmann's out_of_range, not a parse_error: named too.
avoid='json.exception' bad "period_1e400.json: not valid JSON: number overflow parsing '1e400'" -- \
  gait simulate period_1e400.json
avoid='json.exception' bad "--z0 [1e400,0,0,0,0,0,0,0,0,0] is not a JSON array of numbers" -- \
  gait solve --distance 1 --z0 '[1e400,0,0,0,0,0,0,0,0,0]'
avoid='json.exception' bad "--weights [1,1e999] is not a JSON array" -- \
  gait solve --distance 1 --weights '[1,1e999]'

bad "missing.json" -- gait simulate missing.json

echo "== 4. false success: arithmetic that loses the target is refused"
bad "--z0[0] = 1e+308" -- gait solve --distance 1 --z0 '[1e308,0,0,0,0,0,0,0.52,0,0.52]'
bad "--z0[0] = 1000000: doubles there are" -- gait solve --distance 1 --tolerance 1e-10 \
  --z0 '[1e6,0,0,0,0,0,0,0.52,0,0.52]'
bad "z0[0] = 1e+308" -- gait simulate z0_far.json
bad "--tolerance 1e-300" -- gait solve --distance 1 --tolerance 1e-300

echo "== 5. unclear messages"
avoid='Terminating|inf|Residual' bad "--distance 1e308" -- gait solve --distance 1e308
avoid='Terminating|inf|Residual' bad "--period 1e300" -- gait solve --distance 1 --period 1e300
avoid='Terminating|inf|Residual' bad "--mu-perp 1e308" -- gait solve --distance 1 --mu-perp 1e308
avoid='Terminating|inf|Residual' bad "raise --steps" -- gait solve --distance 1 --mu-perp 400
bad "raise --steps" -- gait wave --mu-perp 400
avoid='2147483648' bad "--angle 1e10" -- gait solve --primitive turn --angle 1e10
bad "split the turn into several (e.g. 3 turns" -- gait solve --primitive turn --angle 7
bad "--period 1e-300" -- gait wave --period 1e-300
bad "alpha_big.json: alpha[0] = 1e+300" -- gait simulate alpha_big.json
bad "alpha_fast.json: the simulation diverged" -- gait simulate alpha_fast.json
avoid='xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx' \
  bad "alpha_text.json: alpha[3] = " -- gait simulate alpha_text.json
bad "period = 1e-300" -- gait simulate period_tiny.json
bad "period = 1e+300" -- gait simulate period_huge.json
bad "model.mu_perp = 1e+308 is out of range [0, 1000]" -- gait simulate mu_big.json
bad "[8, 1e+06]" -- gait wave --steps 99999999999999999999
bad "[1, 1000]" -- gait bench --repeats 0
bad "unknown command 'foo'" -- gait foo
bad "unknown command 'foo'" -- foo
bad "unknown command 'bar'" -- gait bar --json
long=$(printf '1,%.0s' $(seq 20000))
bad "--z0 '[${long:0:20}" -- gait solve --distance 1 --z0 "[$long"
bad "--weights" -- gait solve --distance 1 --weights "{\"a\": [$long 1]}"
# A long value is not echoed back whole, whichever message names it (bad: at most 400 characters).
huge=$(printf 'x%.0s' $(seq 5000))
bad "unknown command 'fooxxxxx" -- gait "foo$huge"
bad "was not expected: --xxxxx" -- gait wave "--$huge"
bad "File does not exist: xxxxx" -- gait simulate "$huge"
bad "--do xxxxx" -- run --sim --fast --no-dds --do "$huge"
bad "--do forward:xxxxx" -- run --sim --fast --no-dds --do "forward:$huge"
bad "--name: robot name 'xxxxx" -- run --sim --fast --no-dds --do hold:1 --name "$huge"
bad "characters): (file): cannot read: File name too long" -- run --sim --fast --no-dds --do hold:1 --config "$huge"
bad "--log /tmp/xxxxx" -- run --sim --fast --no-dds --do hold:1 --log "/tmp/$huge"
bad "unknown topic 'xxxxx" -- echo "$huge"
bad "unknown field 'xxxxx" -- publish eel/cmd_vel "{\"$huge\": 1}"

echo "== 6. output errors are errors"
cases=$((cases + 1))
"$anguilla" gait wave --json >/dev/full 2>"$top/err" && fail_case "wave > /dev/full" "exit 0"
"$anguilla" gait wave >/dev/full 2>>"$top/err" && fail_case "wave text > /dev/full" "exit 0"
"$anguilla" gait solve --distance 1 --json >/dev/full 2>>"$top/err" && fail_case "solve > /dev/full" "exit 0"
"$anguilla" gait simulate g.json --json >/dev/full 2>>"$top/err" && fail_case "simulate > /dev/full" "exit 0"
"$anguilla" gait simulate g.json --trajectory >/dev/full 2>>"$top/err" && fail_case "simulate --trajectory > /dev/full" "exit 0"
"$anguilla" gait paper --no-convergence >/dev/full 2>>"$top/err" && fail_case "paper > /dev/full" "exit 0"
"$anguilla" gait bench --repeats 1 --json >/dev/full 2>>"$top/err" && fail_case "bench > /dev/full" "exit 0"
"$anguilla" gait plot g.json -o "$top/p.png" --json >/dev/full 2>>"$top/err" && fail_case "plot > /dev/full" "exit 0"
"$anguilla" topics --wait 0 >/dev/full 2>>"$top/err" && fail_case "topics > /dev/full" "exit 0"
"$anguilla" gait solve --help >/dev/full 2>>"$top/err" && fail_case "--help > /dev/full" "exit 0"
"$anguilla" --version >/dev/full 2>>"$top/err" && fail_case "--version > /dev/full" "exit 0"
[[ $(grep -c "cannot write the results to stdout: No space left on device" "$top/err") -eq 11 ]] ||
  fail_case "> /dev/full" "not every command said so: $(cat "$top/err")"
bad "/dev/full" -- gait solve --distance 1 -o /dev/full
# --help and --version (CLI11's Success) print and exit 0 when stdout takes them.
cases=$((cases + 1))
[[ $("$anguilla" --version 2>&1) == "anguilla 0.1.0" ]] || fail_case "--version" "$("$anguilla" --version 2>&1)"
"$anguilla" run --help 2>&1 | grep -q -- "--config TEXT" || fail_case "run --help" "no --config in the help"
# The runtime's outputs: a run that lost its transcript, plot or report did not succeed.
# (Their runs print progress on stderr first: the error is the last line.)
last_line_error() {  # last_line_error TEXT ARGS...: exit != 0, the last stderr line names TEXT
  cases=$((cases + 1))
  local want=$1
  shift
  run -- "$@"
  [[ $rc -ne 0 && $rc -ne 124 ]] || fail_case "${*: -4}" "exit $rc"
  [[ "$(tail -n 1 <<<"$err")" == *"$want"* ]] || fail_case "${*: -4}" "last line: $err"
  check_clean "${*: -4}"
}
printf 'eel.hold{seconds = 0.2}\n' >"$top/hold.lua"
printf 'test("holds", function() eel.hold{seconds = 0.2} end)\n' >"$top/hold_test.lua"
last_line_error "--plot /dev/full: cannot write the plot: No space left on device" \
  run --sim --fast --no-dds --quiet --do hold:0.2 --plot /dev/full
last_line_error "--transcript /dev/full: No space left on device" \
  run --sim --fast --no-dds --quiet "$top/hold.lua" --transcript /dev/full
last_line_error "--junit /dev/full: write failed: No space left on device" \
  test "$top/hold_test.lua" --junit /dev/full
last_line_error "--output /dev/full: cannot write the plot: No space left on device" \
  gait plot g.json -o /dev/full
cases=$((cases + 1))
"$anguilla" check "$top/hold.lua" >/dev/full 2>"$top/err" && fail_case "check > /dev/full" "exit 0"
"$anguilla" test "$top/hold_test.lua" >/dev/full 2>>"$top/err" && fail_case "test > /dev/full" "exit 0"
[[ $(grep -c "cannot write the results to stdout: No space left on device" "$top/err") -eq 2 ]] ||
  fail_case "check/test > /dev/full" "$(cat "$top/err")"

echo "== 7. anguilla sim checks everything before it opens the CAN socket"
sim() { bad "$1" -- sim --can vcan0 "${@:2}"; }
sim "--duration nan" --duration nan
sim "--duration -1" --duration -1
sim "--duration inf" --duration inf
sim "--duration 1e300" --duration 1e300
sim "--report-period nan" --report-period nan
sim "--report-period -1" --report-period -1
sim "--fault 'stuck:2@1:3': time 1:3" --fault stuck:2@1:3
sim "--fault 'stuck:2@inf': time inf" --fault stuck:2@inf
sim "--fault 'stuck:2@-1': time -1" --fault stuck:2@-1
sim "--fault 'stuck:2@0x1': time 0x1 is not a number" --fault stuck:2@0x1
sim "--fault 'stuck: 2@1': node ' 2' is not an integer" --fault "stuck: 2@1"
sim "--fault 'stuck:x@1': node x" --fault stuck:x@1
sim "--fault 'stuck:2': expected" --fault stuck:2
sim "unknown kind 'bogus'" --fault bogus:2@1
sim "node 9 is not one of --nodes" --fault stuck:9@1
sim "would never fire within --duration 3" --fault stuck:2@5 --duration 3
sim "--seed -1" --seed -1
sim "--seed 1.5" --seed 1.5
sim "--seed 99999999999999999999" --seed 99999999999999999999
sim "--servo-period-us 5" --servo-period-us 5
sim "--servo-period-us nan" --servo-period-us nan
sim "--bandwidth-hz 500 with --servo-period-us 1000" --bandwidth-hz 500
sim "--counts-per-radian 0" --counts-per-radian 0
sim "--max-velocity 0" --max-velocity 0
sim "--encoder-noise -1" --encoder-noise -1
sim "--nodes 1,2,3 names 3 drives" --nodes 1,2,3
sim "node id 1 used twice" --nodes 1,1,2,3
sim "--nodes 0x1,2,3,4: entry 1 0x1 is not an integer" --nodes 0x1,2,3,4
sim "--nodes ' 1,2,3,4': entry 1 ' 1' is not an integer" --nodes " 1,2,3,4"
sim "--nodes 1,,2,3,4: entry 2 '' is not an integer" --nodes 1,,2,3,4
sim "--nodes 1,2,3,4,: entry 5 '' is not an integer" --nodes 1,2,3,4,
sim "--nodes '': entry 1 '' is not an integer" --nodes ""
sim "--nodes 1,2,3,200: entry 4 200 is out of range [1, 127]" --nodes 1,2,3,200
sim "--links 2" --links 2
sim "--mu-perp 1e308" --mu-perp 1e308
bad "--can '' is not a network interface name" -- sim --can ""
bad "--can 'a/b'" -- sim --can a/b
bad "--can 'an-interface-name-too-long'" -- sim --can an-interface-name-too-long
# The control: good options fail only at the socket (no CAN in this namespace, or no vcan9).
bad "SocketCAN" -- sim --can vcan9 --duration 1

echo "== 8. the DDS tools"
bad "--timeout nan" -- echo eel/state -n 1 --timeout nan
bad "--timeout -1" -- echo eel/state -n 1 --timeout -1
bad "--timeout inf" -- echo eel/state -n 1 --timeout inf
bad "--timeout 1e300" -- echo eel/state -n 1 --timeout 1e300
bad "--count -1" -- echo eel/state -n -1
bad "--timeout nan" -- publish eel/cmd_vel '{}' --timeout nan
bad "--timeout 1e300" -- publish eel/cmd_vel '{}' --timeout 1e300
bad "--rate nan" -- publish eel/cmd_vel '{}' --rate nan
bad "--rate 0" -- publish eel/cmd_vel '{}' --rate 0
bad "--rate 1e9" -- publish eel/cmd_vel '{}' --rate 1e9
bad "--linger inf" -- publish eel/cmd_vel '{}' --linger inf
bad "--linger -5" -- publish eel/cmd_vel '{}' --linger -5
bad "--count 0" -- publish eel/cmd_vel '{}' --count 0
bad "--wait-readers -1" -- publish eel/cmd_vel '{}' --wait-readers -1
bad "--settle nan" -- publish eel/cmd_vel '{}' --settle nan
bad "--wait nan" -- topics --wait nan
bad "--wait -1" -- topics --wait -1
bad "--domain 233" -- topics --domain 233
bad "--domain abc" -- topics --domain abc
bad "ROS_DOMAIN_ID=999 is out of range [0, 232]" ROS_DOMAIN_ID=999 -- topics --wait 0
bad "ROS_DOMAIN_ID=abc is not an integer" ROS_DOMAIN_ID=abc -- topics --wait 0
bad "ANGUILLA_DDS_DOMAIN=-1" ANGUILLA_DDS_DOMAIN=-1 -- topics --wait 0
bad "reason: the string has a NUL character at byte 1" -- \
  publish eel/mission/command '{"command":1,"reason":"a\u0000b"}'
bad "mission: the string has a NUL character" -- publish eel/mission/status '{"mission":"\u0000"}'
bad "header.frame_id: the string has a NUL character" -- \
  publish eel/pose '{"header":{"frame_id":"wor\u0000ld"}}'
bad "name[1]: the string has a NUL character" -- \
  publish eel/joint_states '{"name":["phi1","ph\u0000i2"]}'
bad "the sample (JSON argument) '{x' is not JSON" -- publish eel/cmd_vel '{x'
bad "the sample: expected a JSON object" -- publish eel/cmd_vel '[1]'
bad "linear: expected a JSON object, got [1,1,1" -- publish eel/cmd_vel "{\"linear\": [$long 1]}"
bad "state: 300 is out of range [0, 255]" -- publish eel/mission/status '{"state":300}'
bad "--stamp-now: rt/eel/cmd_vel has no header" -- publish eel/cmd_vel '{}' --stamp-now
bad "unknown topic 'eel/posse'" -- echo eel/posse -n 1 --timeout 1
printf '<?xml version="1.0"?>\n<dds><profiles><participant profile_name="x"><oops/>\n' >"$top/bad.xml"
bad "cannot load DDS XML profiles from $top/bad.xml" -- topics --wait 0 --dds-profile "$top/bad.xml"
avoid='json.exception' bad "the sample (JSON argument) '{\"linear\":{\"x\":1e400}}' is not JSON: number overflow" -- \
  publish eel/cmd_vel '{"linear":{"x":1e400}}'
# Ctrl-C ends a long wait between samples (publish) or for samples (echo), and says so.
# The Ctrl-C comes once the command has taken SIGINT over (its masks in /proc say so: the bus
# tools block it for a signal thread of their own first thing), not after a fixed time a
# loaded host may not give.
catches_sigint() {  # catches_sigint PID: SIGINT (2, bit 1) is caught or blocked (sigwait)
  local caught blocked
  caught=$(awk '/^SigCgt:/ {print $2}' "/proc/$1/status" 2>/dev/null) || return 1
  blocked=$(awk '/^SigBlk:/ {print $2}' "/proc/$1/status" 2>/dev/null) || return 1
  [[ -n "$caught" && -n "$blocked" ]] && (( ((16#$caught | 16#$blocked) >> 1) & 1 ))
}
interrupt_case() {  # interrupt_case TEXT ARGS...: SIGINT once caught ends it within 10 s, saying TEXT
  cases=$((cases + 1))
  local want=$1
  shift
  "$anguilla" "$@" >/dev/null 2>"$top/err" &
  local pid=$!
  local waited=0
  until catches_sigint "$pid" || ! kill -0 "$pid" 2>/dev/null || [[ $waited -ge 600 ]]; do
    sleep 0.1
    waited=$((waited + 1))
  done
  kill -INT "$pid"
  waited=0
  while kill -0 "$pid" 2>/dev/null && [[ $waited -lt 100 ]]; do sleep 0.1; waited=$((waited + 1)); done
  if kill -0 "$pid" 2>/dev/null; then
    fail_case "$*" "still running 10 s after Ctrl-C"
    kill -KILL "$pid"
  fi
  wait "$pid"
  local status=$?
  [[ $status -ne 0 ]] || fail_case "$*" "exit 0 after Ctrl-C"
  grep -q -- "$want" "$top/err" || fail_case "$*" "$(cat "$top/err")"
}
interrupt_case "rt/eel/cmd_vel: interrupted after writing 1 of 3 samples" \
  publish eel/cmd_vel '{}' --count 3 --rate 0.01
interrupt_case "rt/eel/cmd_vel: interrupted after writing 1 of 2 samples" \
  publish eel/cmd_vel '{}' --count 2 --rate 0.001 --timeout 1
interrupt_case "rt/eel/state: interrupted after receiving 0 of 1 samples" echo eel/state -n 1
interrupt_case "interrupted while waiting for readers of rt/eel/cmd_vel" \
  publish eel/cmd_vel '{}' --wait-readers 1 --timeout 60
interrupt_case "interrupted while waiting for rt/eel/safety" recover --timeout 60
interrupt_case "rt/eel/cmd_vel: interrupted during --linger 60" publish eel/cmd_vel '{}' --linger 60
interrupt_case "interrupted while waiting 60 s for discovery (--wait)" topics --wait 60
# Fast DDS's blocking wait for acknowledgments: a reader stopped (SIGSTOP) once its writer matched
# never acknowledges, so publish waits for it until Ctrl-C. Each step waits on its event (no
# fixed sleeps): publish says when the reader matched, then the reader is stopped, then publish
# is let write (--wait-file), then Ctrl-C comes once the sample is out. The reader's lease is an
# hour (a profile of its own), so its participant is never dropped while stopped, which would
# count the sample as acknowledged.
wait_file_for() {  # wait_file_for FILE REGEX WHAT: until FILE has a line matching REGEX (60 s)
  local waited=0
  until grep -q -- "$2" "$1" 2>/dev/null; do
    [[ $waited -lt 600 ]] || { fail_case "$3" "waited 60 s for: $3"; return 1; }
    sleep 0.1
    waited=$((waited + 1))
  done
}
"$py" - "$here/../../runtime/bus/profiles/anguilla_profiles.xml" "$top/long_lease.xml" <<'PYEOF'
import re, sys
text = open(sys.argv[1]).read()
text, n = re.subn(r"(<leaseDuration>\s*<sec>)\d+(</sec>)", r"\g<1>3600\g<2>", text)
assert n == 1, "no leaseDuration in the profile"
open(sys.argv[2], "w").write(text)
PYEOF
cases=$((cases + 1))
ack_case="publish to a stopped reader, then Ctrl-C"
"$anguilla" echo eel/cmd_vel --dds-profile "$top/long_lease.xml" >/dev/null 2>&1 &
stopped_reader=$!
rm -f "$top/go"
"$anguilla" publish eel/cmd_vel '{}' --wait-readers 1 --settle 0 --wait-file "$top/go" --print \
  --timeout 120 >"$top/pub.out" 2>"$top/err" &
publisher=$!
if wait_file_for "$top/err" "reader(s) matched" "publish matching the reader"; then
  kill -STOP "$stopped_reader"
  touch "$top/go"
  if wait_file_for "$top/pub.out" "linear" "publish writing its sample"; then
    kill -INT "$publisher"
    waited=0
    while kill -0 "$publisher" 2>/dev/null && [[ $waited -lt 100 ]]; do sleep 0.1; waited=$((waited + 1)); done
  fi
fi
kill -KILL "$publisher" 2>/dev/null && fail_case "$ack_case" "still running 10 s after Ctrl-C"
wait "$publisher"
status=$?
[[ $status -ne 0 ]] || fail_case "$ack_case" "exit 0 after Ctrl-C"
grep -q "rt/eel/cmd_vel: interrupted while waiting for the readers to acknowledge" "$top/err" ||
  fail_case "$ack_case" "$(cat "$top/err")"
kill -CONT "$stopped_reader" 2>/dev/null
kill "$stopped_reader" 2>/dev/null
wait "$stopped_reader" 2>/dev/null
# echo's samples that cannot be written end it with an error.
"$anguilla" publish eel/mission/status '{"mission":"full","state":1}' --linger 120 >/dev/null 2>&1 &
publisher=$!
cases=$((cases + 1))
timeout 90 "$anguilla" echo eel/mission/status -n 1 --timeout 60 >/dev/full 2>"$top/err"
rc=$?
[[ $rc -ne 0 && $rc -ne 124 ]] || fail_case "echo > /dev/full" "exit $rc"
grep -q "cannot write the results to stdout" "$top/err" || fail_case "echo > /dev/full" "$(cat "$top/err")"
kill "$publisher" 2>/dev/null
wait "$publisher" 2>/dev/null

echo "== 9. anguilla run / check / test: the same classes for the runtime's options"
rn() { bad "$1" -- run --sim --fast --no-dds --quiet --do forward:1 "${@:2}"; }
rn "--fixes nan" --fixes nan
rn "--fixes -1" --fixes -1
rn "--fixes 1x" --fixes 1x
# Underflow: one message wherever a number is read (options, --do steps, -p parameters).
tiny="is too small for a double (it would round to 0)"
rn "--fixes 1e-400 $tiny" --fixes 1e-400
bad "--do hold:1e-400: duration '1e-400' $tiny" -- run --sim --fast --no-dds --do hold:1e-400
rn "--log-rate inf" --log-rate inf
rn "--log-rate 0" --log-rate 0
rn "--seed -1" --seed -1
rn "--seed 1.5" --seed 1.5
rn "--log: the value is empty" --log ''
rn "--plot: the value is empty" --plot ''
rn "--log $top is a folder" --log "$top"
rn "--plot $top/no/x.png: there is no folder" --plot "$top/no/x.png"
rn "--fault 'fault:9@1': joint 9 is out of range [1, 4]" --fault fault:9@1
rn "--fault 'fault:0x2@1': joint 0x2 is not an integer" --fault fault:0x2@1
rn "--fault 'fault: 2@1': joint ' 2' is not an integer" --fault "fault: 2@1"
rn "--fault 'fault:+-2@1': joint +-2" --fault fault:+-2@1
rn "--fault 'fault:2@0x1': time 0x1 is not a number" --fault fault:2@0x1
rn "--fault 'fault:2@ 1': time ' 1' is not a number" --fault "fault:2@ 1"
rn "--fault 'fault:2@1s': time 1s is not a number" --fault fault:2@1s
rn "--fault 'fault:2@1e7': time 1e7 is out of range [0, 1e+06]" --fault fault:2@1e7
rn "--fault 'fault:2@nan'" --fault fault:2@nan
rn "--fault 'bogus:2@1': unknown kind" --fault bogus:2@1
bad "--do forward:nan" -- run --sim --fast --no-dds --do forward:nan
bad "--do turn:200deg" -- run --sim --fast --no-dds --do turn:200deg
bad "--do forward:1abc" -- run --sim --fast --no-dds --do forward:1abc
bad "nothing to do" -- run --sim --fast --no-dds
bad "not both" -- run --sim --fast --no-dds "$top/none.lua" --do forward:1
bad "no such mission file" -- run --sim --fast --no-dds "$top/none.lua"
bad "--transcript: the value is empty" -- run --sim --fast --no-dds "$top/none.lua" --transcript ''
bad "--junit $top is a folder" -- test "$top/none.lua" --junit "$top"
bad "no such mission file" -- check "$top/none.lua"
# A long path keeps its head and its file name (the error line cuts only the middle).
deep="$top/$(printf 'd%.0s' $(seq 250))/survey_north.lua"
bad "/survey_north.lua (" -- check "$deep"
# A path that cannot be reached is not "no such mission file": the system's reason is told.
ln -s loop.lua "$top/loop.lua"
bad "$top/loop.lua: cannot read the mission file: Too many levels of symbolic links" -- check "$top/loop.lua"
# An output that is a FIFO would block for ever (no reader): refused before the run.
mkfifo "$top/ff"
limit=20 bad "--transcript $top/ff is a FIFO (named pipe), not a regular file" -- \
  run --sim --fast --no-dds "$top/hold.lua" --transcript "$top/ff"
limit=20 bad "--junit $top/ff is a FIFO (named pipe), not a regular file" -- \
  test "$top/hold.lua" --junit "$top/ff"
good -- run --sim --fast --no-dds --quiet "$top/hold.lua" --transcript /dev/null
# Mission parameters (-p) are read as strictly as options: decimal only.
printf 'local side = mission.param("side", 1.0, {min = 0, max = 5})\nlocal laps = mission.param("laps", 2, {min = 1, max = 9})\n' >"$top/params.lua"
for p in side=0x1 "side= 1" "side=1 " side=1e400 side=1,5 laps=0x2 "laps= 2" laps=2.0 laps=1e1; do
  keep_stdout=1 bad "-p $p is " -- check "$top/params.lua" -p "$p"
done
keep_stdout=1 good -- check "$top/params.lua" -p side=+2.5e-1 -p laps=+3
keep_stdout=1 bad "-p side=1e-400 $tiny" -- check "$top/params.lua" -p side=1e-400
keep_stdout=1 bad "-p side=xxxxx" -- check "$top/params.lua" -p "side=$(printf 'x%.0s' $(seq 5000))"
keep_stdout=1 bad "unknown parameter -p xxxxx" -- check "$top/params.lua" -p "$(printf 'x%.0s' $(seq 5000))=1"
rn "--name: robot name 'a b' is not valid" --name "a b"
rn "--name: robot name 'Eel-2' is not valid" --name Eel-2
bad "--name: robot name 'x/y' is not valid" -- teleop --headless --no-dds --name x/y
bad "--seed nan" -- check "$top/none.lua" --seed nan
bad "$top: is a folder, not a mission file" -- check "$top"
bad "/dev/zero: is not a regular file" -- check /dev/zero
limit=20 bad "/dev/zero:0: (file): cannot read: it is larger than 1 MiB" -- check "$top/hold.lua" --config /dev/zero
# An empty value is an error, never "left out" (which would mean REEL II's file, no report).
bad "--config: the value is empty" -- check "$top/none.lua" --config ''
bad "--config: the value is empty" -- test "$top/none.lua" --config ''
bad "--junit: the value is empty" -- test "$top/none.lua" --junit ''
bad "--config: the value is empty" -- sim --config ''
bad "--transcript: the value is empty" -- teleop --headless --mission "$top/none.lua" --transcript ''

# Each in range, together impossible for the simulated drives (issue 22 class 1): a servo
# period longer than the control period spun at start-up while memory grew by gigabytes; one
# that does not divide it ran the plant slower than the clock.
printf 'control:\n  rate_hz: 2000\n' >"$top/r2000.yaml"
printf 'control:\n  rate_hz: 400\n' >"$top/r400.yaml"
limit=30 rn "control.rate_hz = 2000 Hz and sim.servo_period_s = 0.001 s" --config "$top/r2000.yaml"
limit=30 bad "control.rate_hz = 400 Hz and sim.servo_period_s = 0.001 s" -- check --config "$top/r400.yaml" "$here/../../scripts/missions/square.lua"
# Every signal that ends a run (SIGHUP: an ssh connection that drops) brings it to its
# controlled stop first: the log ends with the step's end and the summary (it ended mid-stream,
# killed by the signal; issue 22 class 4). Sent once the run is up (its log has begun).
for sig in HUP QUIT USR1; do
  cases=$((cases + 1))
  rm -f "$top/sig.jsonl"
  "$anguilla" run --sim --no-dds --quiet --do hold:600 --log "$top/sig.jsonl" >/dev/null 2>"$top/sig.err" &
  pid=$!
  waited=0
  until grep -q '"event":"safety"' "$top/sig.jsonl" 2>/dev/null || [[ $waited -ge 600 ]]; do
    sleep 0.1
    waited=$((waited + 1))
  done
  kill -"$sig" "$pid"
  waited=0
  while kill -0 "$pid" 2>/dev/null && [[ $waited -lt 300 ]]; do sleep 0.1; waited=$((waited + 1)); done
  kill -KILL "$pid" 2>/dev/null && fail_case "run, SIG$sig" "still running 30 s after the signal"
  wait "$pid"
  status=$?
  [[ $status -eq $((128 + $(kill -l "$sig"))) ]] || fail_case "run, SIG$sig" "exit $status"
  grep -q '"event":"step_end".*"aborted: SIG'"$sig"'"' "$top/sig.jsonl" &&
    grep -q '"event":"summary"' "$top/sig.jsonl" ||
    fail_case "run, SIG$sig" "the log has no step_end and summary: $(tail -c 300 "$top/sig.jsonl")"
done
# A mission saved with a UTF-8 byte order mark runs, as plain Lua runs it (it failed with
# "syntax error near '<\239>'"; issue 22 class 7), and so does a module required with one.
mkdir -p "$top/bom/lib"
printf '\xef\xbb\xbflocal m = require("bommod")\nlog.info("bom " .. m.n)\n' >"$top/bom/m.lua"
printf '\xef\xbb\xbfreturn {n = 7}\n' >"$top/bom/lib/bommod.lua"
good -- check "$top/bom/m.lua"  # fails if either could not be loaded, or m.n were nil
# Outputs that do not exist yet are still the same file under another spelling (they were
# compared only once written: --plot replaced the log with the picture; issue 22 class 5).
rn "--plot ./n.x is --log n.x" --log n.x --plot ./n.x
mkdir -p "$work/a"
rn "--plot a/../n.x is --log n.x" --log n.x --plot a/../n.x
rmdir "$work/a"
ln -s not_yet.jsonl "$work/dangling.jsonl"
rn "--plot dangling.jsonl is --log not_yet.jsonl" --log not_yet.jsonl --plot dangling.jsonl
rm -f "$work/dangling.jsonl"
# A result written in one piece to a symbolic link writes the link's target, and the link
# stays a link (it was renamed over: --junit /dev/stdout replaced /dev/stdout with a file).
printf 'test("t", function() end)\n' >"$top/one_test.lua"
printf 'earlier\n' >"$work/target.xml"
ln -s target.xml "$work/link.xml"
changes="target.xml" good -- test "$top/one_test.lua" --junit link.xml
[[ -L "$work/link.xml" ]] || fail_case "--junit link.xml" "the link was replaced by a file"
grep -q "<testsuites" "$work/target.xml" || fail_case "--junit link.xml" "the link's target has no report"
rm -f "$work/link.xml" "$work/target.xml"
# The kept safety state (--state-dir): never read through a FIFO or a link (it hung, or read
# /dev/zero for ever), a folder it cannot write in is refused before anything moves, and no
# output may be it.
mkdir -p "$top/state"
mkfifo "$top/state/fifo.safety.json"
limit=30 run -- run --sim --fast --no-dds --quiet --name fifo --state-dir "$top/state" --do hold:1
cases=$((cases + 1))
[[ $rc -ne 124 ]] || fail_case "--state-dir with a FIFO" "hung"
grep -q "cannot be read (it is a FIFO, not a regular file): taken as STOPPED" <<<"$err" ||
  fail_case "--state-dir with a FIFO" "$err"
ln -s /dev/zero "$top/state/zero.safety.json"
limit=30 run -- run --sim --fast --no-dds --quiet --name zero --state-dir "$top/state" --do hold:1
cases=$((cases + 1))
grep -q "cannot be read (it is a symbolic link" <<<"$err" || fail_case "--state-dir with /dev/zero" "$err"
[[ "$(readlink "$top/state/zero.safety.json")" != /dev/zero ]] ||
  fail_case "--state-dir with /dev/zero" "the link was written through, not replaced"
rn "the safety state folder /proc: cannot write in it" --state-dir /proc
rn "the kept safety state $top/state/eel.safety.json is --log" --state-dir "$top/state" --log "$top/state/eel.safety.json"
printf 'test("t", function() sim.fault{kind = "fault", joint = 1, at = 2e6} end)\n' >"$top/at_huge.lua"
run -- test "$top/at_huge.lua"
cases=$((cases + 1))
[[ $rc -eq 1 ]] && grep -q "sim.fault: at=2000000 is out of range: mission time \[s\] in \[0, 1e6\]" <<<"$out" ||
  fail_case "sim.fault at 2e6" "exit $rc: $out"

echo "== 10. anguilla teleop: options, the terminal, the robot file's teleop section"
bad "needs a terminal on stdin and stdout" -- teleop --sim --fast --no-dds
bad "--headless takes its commands from DDS: it excludes --no-dds" -- teleop --headless --no-dds
bad "--log: the value is empty" -- teleop --headless --log ''
bad "--log $top is a folder" -- teleop --headless --log "$top"
bad "--can and --sim/--fast exclude each other" -- teleop --headless --can vcan0 --sim
printf 'teleop:\n  deadman_s: 0\n' >"$top/deadman.yaml"
bad "teleop.deadman_s: must be in [0.05, 60] s (got 0)" -- teleop --headless --config "$top/deadman.yaml"
printf 'teleop:\n  key_deadman: 1\n' >"$top/key.yaml"
bad "did you mean teleop.key_deadman_s?" -- teleop --headless --config "$top/key.yaml"
bad "--fixes nan" -- teleop --headless --fixes nan
bad "--mission runs in real time: it excludes --fast" -- teleop --sim --fast --mission "$top/none.lua"
bad "no such mission file" -- teleop --headless --mission "$top/none.lua"
bad "-p and --transcript need --mission FILE.lua" -- teleop --headless -p side=1
bad "--mission: the value is empty" -- teleop --headless --mission ''

echo "== 11. anguilla recover"
bad "--timeout nan" -- recover --timeout nan
bad "--timeout 0" -- recover --timeout 0
bad "--timeout 1e300" -- recover --timeout 1e300
bad "--name" -- recover --name Eel-2
bad "--reason" -- recover --reason "$(printf 'x%.0s' $(seq 300))"
bad "no safety status on rt/eel/safety within 0.5 s" -- recover --timeout 0.5
bad "no safety status on rt/eel2/safety" -- recover --timeout 0.5 --name eel2

[[ -z "$(ls -A "$TMPDIR")" ]] || fail_case "TMPDIR" "left behind: $(ls -A "$TMPDIR")"
echo "bad input: $cases cases, $failures failures"
[[ $failures -eq 0 ]]
