#!/usr/bin/env bash
# The runtime core's speed (docs/design.md "Measured"), printed as figures:
#  1. real time at 200 Hz (`anguilla run --sim`, the simulated driver in a thread of its own)
#     while solves run on the worker: control-loop CPU per cycle (median, p99), deadline
#     misses, and each period's solve time against the period's length, over ~60 s of steps;
#  2. `--sim --fast` on a ten-period mission: speed-up over real time with a cold cache
#     (--no-cache) and with a warm one (a second run over the same cache folder).
#   tests/benchmarks/run_runtime_bench.sh [BUILD_DIR]
# Runs without DDS (--no-dds): the bus's own figures are run_dds_bench.sh's.
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$top/build}
anguilla="$build/bin/anguilla"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
py=/usr/bin/python3

mission=(--do forward:3.0 --do turn:90deg --do parallel:1.0 --do forward:1.5 --do parallel:-0.5)

echo "== real time, 200 Hz, $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
"$anguilla" run --sim --no-dds --no-cache --quiet "${mission[@]}" --log "$tmp/rt.jsonl" || true
"$py" - "$tmp/rt.jsonl" <<'PY'
import json, sys
ev = [json.loads(l) for l in open(sys.argv[1])]
s = [e for e in ev if e["event"] == "summary"][0]
p = [e for e in ev if e["event"] == "period"]
print(f"  {s['sim_s']:.1f} s run, {s['periods']} periods: control CPU per cycle median "
      f"{s.get('cycle_cpu_us_median', float('nan')):.1f} us, p99 {s.get('cycle_cpu_us_p99', float('nan')):.1f} us; "
      f"deadline misses {s['deadline_misses']}; fallbacks {s['fallbacks']}")
ms = sorted(e["solve_ms"] for e in p if e["source"] == "solved")
if ms:
    print(f"  solve time per period: median {ms[len(ms)//2]:.0f} ms, max {ms[-1]:.0f} ms "
          f"(period 6283 ms: {100*ms[-1]/6283:.1f} % of it at most)")
PY

echo "== --sim --fast, ten-period mission"
for label in cold warm; do
  flags=(--no-cache)
  if [[ $label == warm ]]; then
    printf 'cache:\n  dir: %s\n' "$tmp/cache" >"$tmp/robot.yaml"
    "$anguilla" run --sim --fast --no-dds --quiet --config "$tmp/robot.yaml" "${mission[@]}" \
      --log /dev/null >/dev/null 2>&1 || true  # fills the cache
    flags=(--config "$tmp/robot.yaml")
  fi
  "$anguilla" run --sim --fast --no-dds --quiet "${flags[@]}" "${mission[@]}" --log "$tmp/$label.jsonl" \
    >/dev/null 2>&1 || true
  "$py" - "$tmp/$label.jsonl" "$label" <<'PY'
import json, sys
s = [json.loads(l) for l in open(sys.argv[1]) if '"summary"' in l][0]
print(f"  {sys.argv[2]} cache: {s['periods']} periods, {s['sim_s']:.1f} s simulated in "
      f"{s['wall_s']:.3f} s wall: {s['sim_s']/s['wall_s']:.0f}x real time")
PY
done
