#!/usr/bin/env bash
# With the default profile no DDS packet leaves loopback; with --dds-network they do.
# Inside this test's private namespace: a veth pair v0/v1 with 10.213.0.1/24 and
# 10.213.0.2/24 (they exist only here), a multicast route via v0, tcpdump on v0 and v1 for
# RTPS (UDP payloads starting with "RTPS", any port).
#  1. the eel peer, `anguilla echo` and `anguilla publish` with the default profile talk for
#     a few seconds (echo must receive, proving the bus was busy): zero RTPS packets on v0/v1.
#  2. control, so that the capture is known to be able to fail: the same with --dds-network
#     (still inside this namespace): RTPS packets appear on v0.
source "$(dirname "$0")/lib.sh"

ip link add v0 type veth peer name v1
ip addr add 10.213.0.1/24 dev v0
ip addr add 10.213.0.2/24 dev v1
ip link set v0 up
ip link set v1 up
ip route add 224.0.0.0/4 dev v0

rtps='udp and udp[8:4] = 0x52545053'  # "RTPS" magic at the start of the UDP payload
capture() {  # capture NAME: starts tcpdump on v0 and v1, waits until both listen
  for dev in v0 v1; do
    tcpdump -i "$dev" -n -U -w "$work/$1.$dev.pcap" "$rtps" 2>"$work/$1.$dev.log" &
    echo $! >"$work/$1.$dev.pid"
  done
  for dev in v0 v1; do
    for _ in $(seq 100); do grep -q "listening on" "$work/$1.$dev.log" && break; sleep 0.05; done
    grep -q "listening on" "$work/$1.$dev.log" || fail "tcpdump on $dev did not start: $(cat "$work/$1.$dev.log")"
  done
}
stop_capture() {  # stop_capture NAME: sets v0 and v1 to the RTPS packet counts
  for dev in v0 v1; do
    kill -INT "$(cat "$work/$1.$dev.pid")"
    wait "$(cat "$work/$1.$dev.pid")" 2>/dev/null || true
  done
  v0=$(tcpdump -r "$work/$1.v0.pcap" -n 2>/dev/null | wc -l)
  v1=$(tcpdump -r "$work/$1.v1.pcap" -n 2>/dev/null | wc -l)
}
traffic() {  # traffic [--dds-network]: 4 s of a busy bus; fails unless echo received samples
  "$EEL_PEER" "$@" --duration 4 --status '{"mission":"leak test","state":1}' >/dev/null &
  local peer=$!
  "$ANGUILLA" publish rt/eel/cmd_vel '{"linear":{"x":0.1}}' "$@" --count 30 --rate 10 >/dev/null &
  local pub=$!
  "$ANGUILLA" echo rt/eel/state --json "$@" --count 50 --timeout 4 >"$work/traffic.recv" ||
    fail "echo received too little ($(wc -l <"$work/traffic.recv") samples): the bus was not busy"
  wait "$peer" "$pub" || true
}

capture localhost
traffic
stop_capture localhost
echo "default profile: $v0 RTPS packets on v0, $v1 on v1"
[[ "$v0" -eq 0 && "$v1" -eq 0 ]] || {
  tcpdump -r "$work/localhost.v0.pcap" -n 2>/dev/null | head -5 >&2
  fail "DDS packets left loopback with the default profile"
}

capture network
traffic --dds-network
stop_capture network
echo "--dds-network (control): $v0 RTPS packets on v0, $v1 on v1"
[[ "$v0" -gt 0 ]] || fail "control failed: no RTPS packet on v0 with --dds-network, so the capture proves nothing"
echo "ok: nothing leaks beyond loopback by default; the capture sees DDS when it is opened"
