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
own_netns() { [[ "$(readlink /proc/$peer_ns_pid/ns/net)" != "$(readlink /proc/$$/ns/net)" ]]; }
wait_until 60 "the peer namespace to be created" own_netns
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
  wait_until 60 "tcpdump on v0 to listen (its log: $work/$1.log)" grep -q "listening on" "$work/$1.log"
}
# packets NAME [FILTER]: RTPS packets captured so far in NAME's capture (matching FILTER).
# tcpdump -U writes each packet as it comes, so the file can be read while it grows.
packets() { tcpdump -r "$work/$1.pcap" -n ${2:+"$2"} 2>/dev/null | wc -l; }
packets_from() { (($(packets "$1" "src host $2") > 0)); }
stop_capture() {  # stop_capture NAME: sets ours / theirs to the RTPS packet counts from
  kill -INT "$(cat "$work/$1.pid")"  # 10.213.0.1 (this namespace) / 10.213.0.2 (peer host)
  wait "$(cat "$work/$1.pid")" 2>/dev/null || true
  ours=$(packets "$1" "src host 10.213.0.1")
  theirs=$(packets "$1" "src host 10.213.0.2")
  all=$(packets "$1")
}
# remote_peer NAME: an eel and a cmd_vel publisher on the peer host, running until
# stop_remote_peer, and announcing: their first packet is in the capture NAME before this
# namespace's participants start. Each is started as nsenter itself (not through on_peer, a
# function: in the background that is a subshell, and killing it would leave the program
# running), with --no-fork, so that the job's pid is the program's and stop_job or the exit
# trap ends it.
remote_peer() {
  nsenter --target "$peer_ns_pid" --net --no-fork "$EEL_PEER" --dds-network --duration 600 \
    --status '{"mission":"remote","state":2}' >/dev/null &
  remote_pids=($!)
  nsenter --target "$peer_ns_pid" --net --no-fork "$ANGUILLA" publish rt/eel/cmd_vel \
    '{"linear":{"x":0.2}}' --dds-network --count 100000 --rate 10 >/dev/null 2>&1 &
  remote_pids+=($!)
  watch "${remote_pids[0]}" "the peer host's dds_eel_peer"
  watch "${remote_pids[1]}" "the peer host's cmd_vel publisher"
  wait_until 60 "an RTPS packet from the peer host (10.213.0.2) on v0" packets_from "$1" 10.213.0.2
}
stop_remote_peer() {
  stop_job "${remote_pids[0]}" "the peer host's dds_eel_peer"
  stop_job "${remote_pids[1]}" "the peer host's cmd_vel publisher"
}
# traffic NAME [--dds-network]: a busy bus (an eel, a cmd_vel publisher, an echo of
# rt/eel/state, each running until stopped), until echo received 50 samples; fails unless it
# did. The UDP sockets (ss) are listed while all three run: once the eel's reader matched the
# publisher and echo received a sample. With --dds-network (the control) it also waits, while
# they run, for their first packet from 10.213.0.1 in the capture NAME, rather than trust that
# one came in time.
traffic() {
  local name=$1
  shift
  "$EEL_PEER" "$@" --duration 600 --status '{"mission":"leak test","state":1}' \
    >"$work/traffic_peer.out" &
  local peer=$!
  watch "$peer" "the local dds_eel_peer"
  "$ANGUILLA" publish rt/eel/cmd_vel '{"linear":{"x":0.1}}' "$@" --count 100000 --rate 10 \
    >/dev/null 2>&1 &
  local pub=$!
  watch "$pub" "the local cmd_vel publisher"
  "$ANGUILLA" echo rt/eel/state --json "$@" >"$work/traffic.recv" 2>"$work/traffic_echo.err" &
  local echo_pid=$!
  watch "$echo_pid" "echo rt/eel/state (its stderr: $work/traffic_echo.err)"
  wait_until 60 "the eel to match the local cmd_vel publisher" \
    matched_above "$work/traffic_peer.out" rt/eel/cmd_vel 0
  wait_until 60 "echo's first rt/eel/state sample" grep -q . "$work/traffic.recv"
  ss -uanH >"$work/sockets.txt"
  wait_until 60 "echo to receive 50 rt/eel/state samples (the bus busy)" \
    eval '(($(wc -l <"$work/traffic.recv") >= 50))'
  if [[ ${1:-} == --dds-network ]]; then
    wait_until 60 "an RTPS packet from 10.213.0.1 on v0 with --dds-network" \
      packets_from "$name" 10.213.0.1
  fi
  stop_job "$echo_pid" "echo rt/eel/state"
  stop_job "$pub" "the local cmd_vel publisher"
  stop_job "$peer" "the local dds_eel_peer"
}

capture localhost
remote_peer localhost
traffic localhost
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
stop_remote_peer

capture network
remote_peer network
traffic network --dds-network
stop_capture network
stop_remote_peer
echo "--dds-network (control): $ours RTPS packets from 10.213.0.1 on v0, $theirs from the peer host"
[[ "$ours" -gt 0 ]] ||
  fail "control failed: no RTPS packet from 10.213.0.1 with --dds-network, so the capture proves nothing"
echo "--dds-network (control): UDP sockets by local address: $(by_address)"
[[ -n "$(addresses | grep -vx '127\.0\.0\.1')" ]] ||
  fail "control failed: ss shows only 127.0.0.1 sockets with --dds-network, so the check proves nothing"
echo "ok: nothing leaks beyond loopback by default, even to a peer that announces on the link;" \
  "the capture sees DDS when it is opened"
