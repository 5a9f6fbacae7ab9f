#!/usr/bin/env bash
# Teleop latency (docs/teleop.md "Speed"): from a key press, or a Twist sample on
# rt/eel/cmd_vel, that starts the eel from rest to the first control cycle whose joint setpoint
# changed (the run log's "latency" events; a Twist from its DDS source timestamp, so the
# transport is included), median and p99; and from Space to the held setpoint (the drive
# step's end, in control cycles). Real time (`--sim`), --no-cache: every start solves its gait.
#   tests/benchmarks/run_teleop_bench.sh [BUILD_DIR] [TRIALS]
# The DDS half runs inside tests/dds/in_netns.sh (a private network namespace).
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$top/build}
trials=${2:-20}
anguilla="$build/bin/anguilla"
tmp=$(mktemp -d)
sock="$tmp/tmux.sock"
tm() { tmux -S "$sock" -f /dev/null "$@"; }
trap 'tm kill-server 2>/dev/null || true; [[ -n "${KEEP:-}" ]] || rm -rf "$tmp"' EXIT
py=/usr/bin/python3
echo "== teleop latency, $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg), $trials trials each"

# Keys: W (one press) starts, Space stops; the deadman is made long so the press alone counts.
printf 'teleop:\n  key_deadman_s: 30.0\n' >"$tmp/robot.yaml"
tm new-session -d -s b -x 100 -y 30 \
  "exec '$anguilla' teleop --sim --no-dds --no-cache --config '$tmp/robot.yaml' --log '$tmp/keys.jsonl' 2>'$tmp/keys.err'"
for _ in $(seq 60); do
  tm capture-pane -p -t b 2>/dev/null | grep -q "teleop has control" && break
  sleep 0.5
done
for _ in $(seq "$trials"); do
  tm send-keys -t b w
  sleep 1.5
  tm send-keys -t b Space
  sleep 2.0
done
tm send-keys -t b Escape
for _ in $(seq 60); do grep -q '"event":"summary"' "$tmp/keys.jsonl" 2>/dev/null && break; sleep 0.5; done

# DDS: one-second bursts of 10 Hz Twist samples; the deadman (0.5 s) stops each.
cat >"$tmp/dds.sh" <<DDS
set -euo pipefail
'$anguilla' teleop --sim --headless --no-cache --log '$tmp/dds.jsonl' 2>'$tmp/dds.err' &
eel=\$!
for _ in \$(seq $trials); do
  '$anguilla' publish eel/cmd_vel '{"linear":{"x":0.1}}' --count 10 --rate 10 --wait-readers 1 --timeout 60 >/dev/null
  sleep 2.0
done
kill -TERM \$eel
wait \$eel || echo "teleop (dds) exited with \$? (see its faults below)"
DDS
"$top/tests/dds/in_netns.sh" bash "$tmp/dds.sh"

"$py" - "$tmp/keys.jsonl" "$tmp/dds.jsonl" <<'PY'
import json, sys
def pct(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, int(q * len(v)))]
for path in sys.argv[1:]:
    ev = [json.loads(l) for l in open(path)]
    lat = [e["ms"] for e in ev if e["event"] == "latency"]
    src = next((e["source"] for e in ev if e["event"] == "latency"), "?")
    s = [e for e in ev if e["event"] == "summary"][-1]
    faults = [e["reason"] for e in ev if e["event"] == "fault"]
    if faults:
        print(f"  ({src}: the run faulted: {faults[0]}; the figures cover the part before it)")
    print(f"  {src:4s} -> first changed setpoint: median {pct(lat, 0.5):6.1f} ms, p99 {pct(lat, 0.99):6.1f} ms "
          f"({len(lat)} starts; {s['fallbacks']} fallbacks, {s['deadline_misses']} deadline misses)")
    solves = [e["solve_ms"] for e in ev if e["event"] == "period" and e["source"] == "solved"]
    if solves:
        print(f"       its gait's solve: median {pct(solves, 0.5):6.1f} ms, p99 {pct(solves, 0.99):6.1f} ms")
    stops = [e for e in ev if e["event"] == "command" and e["command"] in ("stop", "deadman")]
    ends = [e for e in ev if e["event"] == "step_end" and e["reason"].startswith("stopped:")]
    gaps = [1e3 * (min((x["t"] for x in ends if x["t"] >= c["t"] - 1e-9), default=float("nan")) - c["t"]) for c in stops]
    gaps = [g for g in gaps if g == g]
    if gaps:
        print(f"       stop ({'space' if src == 'keys' else 'deadman'}) -> joints held: median {pct(gaps, 0.5):5.1f} ms, "
              f"p99 {pct(gaps, 0.99):5.1f} ms (control period 5 ms)")
PY
