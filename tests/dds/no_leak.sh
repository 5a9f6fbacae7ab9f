#!/usr/bin/env bash
# With the default profile no DDS packet leaves loopback, even with a remote DDS peer on a
# link that would answer it; with --dds-network packets do leave.
#
# Two network namespaces, both private to this test (in_netns.sh gives the first; the
# second, "the peer host", is a nested `unshare --net` inside it), joined by a veth pair:
#   first namespace (the eel host)  v0 10.213.0.1/24  -- veth --  v1 10.213.0.2/24  peer host
# The peer host runs an eel and a cmd_vel publisher with --dds-network: they announce by
# multicast and unicast on the link, so a participant of the first namespace that listened
# beyond loopback would discover them and answer by unicast to 10.213.0.2, out of v0.
# tcpdump on v0 keeps RTPS packets (UDP payloads starting with "RTPS", any port).
#  1. default profile in the first namespace (the eel peer, `anguilla echo`, `anguilla
#     publish`; echo must receive, proving the bus was busy): zero RTPS packets from
#     10.213.0.1 on v0, while the peer host's packets from 10.213.0.2 are seen on v0 (the
#     control that the capture sees the link and the peer really announces). `ss -uan`
#     meanwhile: every UDP socket of the first namespace is bound to 127.0.0.1.
#  2. control, so that both checks are known to be able to fail: the same with --dds-network
#     in the first namespace: RTPS packets from 10.213.0.1 appear on v0, and ss shows UDP
#     sockets bound beyond 127.0.0.1.
source "$(dirname "$0")/lib.sh"

# The peer host: a network namespace held open by a sleeping process (killed on exit with
# the other jobs), with v1 moved into it.
unshare --net sleep 1000 &
peer_ns_pid=$!
for _ in $(seq 100); do
  [[ "$(readlink /proc/$peer_ns_pid/ns/net)" != "$(readlink /proc/$$/ns/net)" ]] && break
  sleep 0.02
done
[[ "$(readlink /proc/$peer_ns_pid/ns/net)" != "$(readlink /proc/$$/ns/net)" ]] ||
  fail "the peer namespace was not created"
on_peer() { nsenter --target "$peer_ns_pid" --net "$@"; }

ip link add v0 type veth peer name v1
ip link set v1 netns "$peer_ns_pid"
ip addr add 10.213.0.1/24 dev v0
ip link set v0 up
ip route add 224.0.0.0/4 dev v0
on_peer ip link set lo up
on_peer ip addr add 10.213.0.2/24 dev v1
on_peer ip link set v1 up
on_peer ip route add 224.0.0.0/4 dev v1

rtps='udp and udp[8:4] = 0x52545053'  # "RTPS" magic at the start of the UDP payload
capture() {  # capture NAME: starts tcpdump on v0, waits until it listens
  tcpdump -i v0 -n -U -w "$work/$1.pcap" "$rtps" 2>"$work/$1.log" &
  echo $! >"$work/$1.pid"
  for _ in $(seq 100); do grep -q "listening on" "$work/$1.log" && break; sleep 0.05; done
  grep -q "listening on" "$work/$1.log" || fail "tcpdump on v0 did not start: $(cat "$work/$1.log")"
}
stop_capture() {  # stop_capture NAME: sets ours / theirs to the RTPS packet counts from
  kill -INT "$(cat "$work/$1.pid")"  # 10.213.0.1 (this namespace) / 10.213.0.2 (peer host)
  wait "$(cat "$work/$1.pid")" 2>/dev/null || true
  ours=$(tcpdump -r "$work/$1.pcap" -n "src host 10.213.0.1" 2>/dev/null | wc -l)
  theirs=$(tcpdump -r "$work/$1.pcap" -n "src host 10.213.0.2" 2>/dev/null | wc -l)
  all=$(tcpdump -r "$work/$1.pcap" -n 2>/dev/null | wc -l)
}
remote_peer() {  # remote_peer: 7 s of an eel and a cmd_vel publisher on the peer host
  on_peer "$EEL_PEER" --dds-network --duration 7 --status '{"mission":"remote","state":2}' \
    >/dev/null &
  remote_pids=($!)
  on_peer "$ANGUILLA" publish rt/eel/cmd_vel '{"linear":{"x":0.2}}' --dds-network \
    --count 60 --rate 10 >/dev/null &
  remote_pids+=($!)
  sleep 1  # the peer host is announcing before this namespace's participants start
}
traffic() {  # traffic [--dds-network]: 4 s of a busy bus; fails unless echo received samples
  "$EEL_PEER" "$@" --duration 4 --status '{"mission":"leak test","state":1}' >/dev/null &
  local peer=$!
  "$ANGUILLA" publish rt/eel/cmd_vel '{"linear":{"x":0.1}}' "$@" --count 30 --rate 10 >/dev/null &
  local pub=$!
  (sleep 2 && ss -uanH >"$work/sockets.txt") &
  local sockets=$!
  "$ANGUILLA" echo rt/eel/state --json "$@" --count 50 --timeout 4 >"$work/traffic.recv" ||
    fail "echo received too little ($(wc -l <"$work/traffic.recv") samples): the bus was not busy"
  wait "$peer" "$pub" "$sockets" || true
}

capture localhost
remote_peer
traffic
stop_capture localhost
echo "default profile: $ours RTPS packets from 10.213.0.1 on v0, $theirs from the peer host"
[[ "$ours" -eq 0 && "$all" -eq "$theirs" ]] || {
  tcpdump -r "$work/localhost.pcap" -n -c 5 "not src host 10.213.0.2" >&2 2>/dev/null || true
  fail "DDS packets left loopback with the default profile"
}
[[ "$theirs" -gt 0 ]] ||
  fail "control failed: no RTPS packet from the peer host on v0, so nothing invited a reply"

# The local addresses of the UDP sockets of this namespace's participants (ss's fourth
# column, "address:port"): at least one, all on 127.0.0.1 (none on 0.0.0.0, *, 10.213.0.1).
addresses() { awk '{a = $4; sub(/:[0-9]+$/, "", a); print a}' "$work/sockets.txt"; }
by_address() { addresses | sort | uniq -c | tr -s ' \n' ' '; }
echo "default profile: UDP sockets by local address: $(by_address)"
[[ -s "$work/sockets.txt" ]] || fail "ss saw no UDP socket while the participants ran"
[[ -z "$(addresses | grep -vx '127\.0\.0\.1')" ]] ||
  { cat "$work/sockets.txt" >&2; fail "a UDP socket is bound beyond 127.0.0.1"; }
wait "${remote_pids[@]}" || true

capture network
remote_peer
traffic --dds-network
stop_capture network
echo "--dds-network (control): $ours RTPS packets from 10.213.0.1 on v0, $theirs from the peer host"
[[ "$ours" -gt 0 ]] ||
  fail "control failed: no RTPS packet from 10.213.0.1 with --dds-network, so the capture proves nothing"
echo "--dds-network (control): UDP sockets by local address: $(by_address)"
[[ -n "$(addresses | grep -vx '127\.0\.0\.1')" ]] ||
  fail "control failed: ss shows only 127.0.0.1 sockets with --dds-network, so the check proves nothing"
echo "ok: nothing leaks beyond loopback by default, even to a peer that announces on the link;" \
  "the capture sees DDS when it is opened"
