#!/usr/bin/env bash
# `anguilla sim --config FILE`: a bad robot file is refused with file:line: key before any
# socket is opened; a good one fills the sim's defaults (--can from can.interface) and flags
# still override it. The development host has no CAN, so a good config fails at the socket:
# the message must then be the socket's, not the config's.
# Usage: sim_config_cli_test.sh ANGUILLA_BINARY
set -euo pipefail
anguilla=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$tmp"

# Runs `anguilla sim ARGS...`, expecting failure; stderr in $tmp/err.
sim_fails() {
  set +e
  "$anguilla" sim --duration 0.2 --report-period 0 "$@" > /dev/null 2> "$tmp/err"
  local rc=$?
  set -e
  [[ $rc -ne 0 ]] || fail "anguilla sim $* succeeded: $(cat "$tmp/err")"
}
# Runs `anguilla sim ARGS...` with a good config: on this host (no CAN) it fails at the
# socket; where the interface exists it runs for 0.2 s. Either way not at the config.
sim_gets_past_config() {
  set +e
  "$anguilla" sim --duration 0.2 --report-period 0 "$@" > /dev/null 2> "$tmp/err"
  local rc=$?
  set -e
  [[ $rc -eq 0 ]] || grep -q "SocketCAN" "$tmp/err" || fail "not a socket error: $(cat "$tmp/err")"
}
expect_err() { grep -qF -- "$1" "$tmp/err" || fail "expected '$1' in: $(cat "$tmp/err")"; }
no_err() { ! grep -qF -- "$1" "$tmp/err" || fail "did not expect '$1' in: $(cat "$tmp/err")"; }

printf '# my robot\nname: mini\ncontrol:\n  rate_hz: 0\n' > bad.yaml
sim_fails --config bad.yaml --can vcan0
expect_err "bad.yaml:4: control.rate_hz: must be in [10, 2000] Hz (got 0)"
no_err "SocketCAN"

printf 'sim:\n  servo:\n    bandwith_hz: 3\n' > typo.yaml
sim_fails --config typo.yaml
expect_err "typo.yaml:3: sim.servo.bandwith_hz: unknown key; did you mean sim.servo.bandwidth_hz? (got 3)"
no_err "SocketCAN"

printf 'can:\n  node_ids: [1, 2, 2, 4]\n' > dup.yaml
sim_fails --config dup.yaml
expect_err "dup.yaml:2: can.node_ids[2]: node id 2 is given twice"
no_err "SocketCAN"

sim_fails --config missing.yaml
expect_err "missing.yaml:0: (file): cannot read: No such file or directory (got $tmp/missing.yaml)"
no_err "SocketCAN"

# A good file: its can.interface is the default of --can; the failure is the socket's.
printf 'name: mini\ncan: {interface: cfgtest7}\n' > good.yaml
sim_gets_past_config --config good.yaml
expect_err "robot 'mini' from good.yaml, CAN interface cfgtest7"
no_err "good.yaml:"

# Flags override the file.
sim_gets_past_config --config good.yaml --can cfgtest3
expect_err "CAN interface cfgtest3"
sim_fails --config good.yaml --nodes 1,2,3
expect_err "--nodes 1,2,3 names 3 drives, --links 5 has 4 joints"
no_err "SocketCAN"

# No --config: REEL II's built-in file (can0).
sim_gets_past_config
expect_err "robot 'eel' from reel2.yaml (built in), CAN interface can0"
echo "sim_config_cli_test: ok"
