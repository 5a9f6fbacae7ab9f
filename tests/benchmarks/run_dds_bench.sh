#!/usr/bin/env bash
# Runs dds_body_state_bench inside a private network namespace (tests/dds/in_netns.sh).
#   tests/benchmarks/run_dds_bench.sh [BUILD_DIR] [bench options, e.g. --duration 20]
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$top/build}
shift || true
exec "$top/tests/dds/in_netns.sh" "$build/bin/dds_body_state_bench" "$@"
