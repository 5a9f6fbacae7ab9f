#!/usr/bin/env bash
# The robot's computer is not a developer's machine: every command works on a locked-down
# system. Each condition runs in namespaces of its own (a private network namespace with only
# loopback, a private mount namespace), so nothing of this host changes:
#   noshm     /dev/shm missing (as in the UML guest): DDS falls back to UDP with one warning
#   roshm     /dev/shm read-only: the same
#   nohome    HOME unset: the gait cache keeps its gaits in memory, with a warning
#   roroot    the root filesystem read-only and HOME unset (only a tmpfs work folder writable)
#   service   a non-root user (nobody) without a terminal, HOME an unwritable folder
# and in each: `run --sim --fast` (DDS on), `check`, `test`, `teleop --headless` (until
# SIGTERM), and `echo` / `topics` against a real-time `run --sim`. Every wait is on its event,
# bounded. Needs root (mount and network namespaces): otherwise skipped (exit 77), never passed.
# Usage: locked_down_test.sh ANGUILLA SOURCE_DIR
set -uo pipefail
anguilla=$(readlink -f "$1")
src=$(cd "$2" && pwd)
if [[ $(id -u) -ne 0 ]] || ! unshare --net --mount true 2>/dev/null; then
  echo "SKIP: needs root for mount and network namespaces"
  exit 77
fi
top=$(mktemp -d)
chmod 755 "$top"
trap 'rm -rf "$top"' EXIT
failures=0
fail() {
  echo "FAIL [$condition] $*" >&2
  failures=$((failures + 1))
}

# in_condition NAME SCRIPT: runs the bash SCRIPT in NAME's namespaces, as NAME's user, with
# $A (anguilla), $SRC and $W (a writable work folder, the current directory) set.
in_condition() {
  local name=$1 script=$2 work="$top/work_$1"
  mkdir -p "$work"
  chmod 777 "$work"
  unshare --net --mount --propagation private bash -s -- "$name" "$anguilla" "$src" "$work" \
    "$script" <<'SETUP'
set -e
name=$1 A=$2 SRC=$3 W=$4 script=$5
ip link set lo up
mount -t tmpfs -o size=64m tmpfs /dev/shm
user_run() { bash -c "$script" _ "$A" "$SRC" "$W"; }
case "$name" in
  noshm)
    d=$(mktemp -d)
    mount -t tmpfs tmpfs "$d"
    for n in null zero full random urandom tty; do touch "$d/$n"; mount --bind "/dev/$n" "$d/$n"; done
    ln -s /proc/self/fd "$d/fd"
    mount --bind "$d" /dev ;;
  roshm) mount -o remount,ro /dev/shm ;;
  nohome) unset HOME ;;
  roroot)
    unset HOME
    mount --bind "$W" "$W"  # stays writable under the read-only root
    mount -o remount,bind,ro / ;;
  service)
    mkdir -p "$W/home"
    chmod 555 "$W/home"
    export HOME="$W/home"
    user_run() {
      setsid setpriv --reuid nobody --regid nogroup --clear-groups --inh-caps=-all \
        bash -c "$script" _ "$A" "$SRC" "$W" </dev/null
    } ;;
esac
cd "$W"
user_run
SETUP
}

# The commands, as a user would type them; each writes what it printed into $W for checks.
commands='
A=$1 SRC=$2 W=$3
cd "$W"
"$A" run --sim --fast --do forward:1.0 >run.out 2>run.err; echo "run $?" >>rc
"$A" check "$SRC/scripts/missions/square.lua" >check.out 2>check.err; echo "check $?" >>rc
"$A" test "$SRC/tests/missions/examples_test.lua" >test.out 2>test.err; echo "test $?" >>rc
# teleop --headless: up (its log has the safety event), then SIGTERM: a controlled end.
"$A" teleop --sim --headless --log teleop.jsonl >teleop.out 2>teleop.err &
t=$!
for _ in $(seq 600); do grep -q "\"event\":\"safety\"" teleop.jsonl 2>/dev/null && break; sleep 0.1; done
kill -TERM $t; wait $t; echo "teleop $?" >>rc
# A real-time robot, watched with echo and topics.
"$A" run --sim --do hold:600 >robot.out 2>robot.err &
r=$!
"$A" echo eel/state -n 1 --timeout 120 >echo.out 2>echo.err; echo "echo $?" >>rc
for _ in $(seq 120); do
  "$A" topics --json --wait 1 >topics.out 2>topics.err && grep -q "rt/eel/state" topics.out && break
done
grep -q "rt/eel/state" topics.out; echo "topics $?" >>rc
kill -INT $r; wait $r || true
'

expect_rc() {  # expect_rc COMMAND: its exit status in rc was 0
  grep -qx "$1 0" "$w/rc" || fail "$1: $(grep "^$1 " "$w/rc"): $(tail -n 3 "$w/$1.err" 2>/dev/null)"
}
for condition in noshm roshm nohome roroot service; do
  w="$top/work_$condition"
  in_condition "$condition" "$commands" || fail "the condition's setup failed"
  for c in run check test teleop echo topics; do expect_rc "$c"; done
  grep -q "^header.stamp.sec" "$w/echo.out" 2>/dev/null || fail "echo printed no state: $(cat "$w/echo.out")"
  for out in run.err check.err test.err teleop.err echo.err robot.err; do
    # No raw system error without the path or resource it concerns.
    if grep -Eq "error: (No such file or directory|Read-only file system|Permission denied)$" "$w/$out"; then
      fail "$out has an error that names no path: $(grep error: "$w/$out")"
    fi
  done
  case "$condition" in
    noshm | roshm)
      for out in run.err teleop.err echo.err robot.err; do
        n=$(grep -c "DDS: shared memory unusable (/dev/shm" "$w/$out")
        [[ $n -eq 1 ]] || fail "$out: $n shared-memory warnings, expected one: $(head -3 "$w/$out")"
      done ;;
    nohome | roroot)
      grep -q "gait cache: .*HOME is not set.*memory only" "$w/run.err" ||
        fail "run gave no memory-only cache warning: $(cat "$w/run.err")" ;;
    service)
      grep -q "gait cache: cannot create the folder $w/home/.cache/anguilla/gaits: Permission denied; gaits are kept in memory only" "$w/run.err" ||
        fail "run gave no unwritable-cache warning: $(cat "$w/run.err")" ;;
  esac
  echo "ok: $condition: $(tr '\n' ' ' <"$w/rc")"
done
if [[ $failures -gt 0 ]]; then
  echo "locked down: $failures failure(s)"
  exit 1
fi
echo "locked down: every command works in every condition"
