# Helpers shared by the DDS test scripts (sourced). Every script runs inside in_netns.sh.
# The binaries come from the environment, set by CTest (tests/dds/CMakeLists.txt):
#   ANGUILLA     the anguilla command
#   EEL_PEER     dds_eel_peer (the eel side: state publisher + validated commands)
#   MALFORMED    dds_malformed_writer
set -euo pipefail
: "${ANGUILLA:?}" "${EEL_PEER:?}"
# The tests choose their domain ids themselves, whatever the calling shell exports.
unset ANGUILLA_DDS_DOMAIN ROS_DOMAIN_ID
PY=/usr/bin/python3
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# Refuse to run DDS outside a private namespace: only lo may exist at start.
require_private_netns() {
  local links
  links=$(ip -o link show | awk -F': ' '{print $2}' | sed 's/@.*//' | sort | tr '\n' ' ')
  [[ "$links" == "lo " ]] || fail "not in a private network namespace (links: $links); run through in_netns.sh"
}
require_private_netns

# stop_job PID: ends a background job of this script, which must still be running (a peer
# that died early fails the test here), and reaps it.
stop_job() {
  kill "$1"
  wait "$1" 2>/dev/null || true
}

# wait_until SECONDS WHAT CMD...: runs CMD every 0.2 s until it succeeds; if SECONDS pass first,
# the test fails naming WHAT. Every wait for an event goes through it (never a bare sleep).
wait_until() {
  local seconds=$1 what=$2
  shift 2
  local deadline=$((SECONDS + seconds))
  until "$@"; do
    ((SECONDS < deadline)) || fail "waited ${seconds} s for $what"
    sleep 0.2
  done
}

# matched_total FILE TOPIC: how many writers of TOPIC (its DDS name) the reader side has ever
# matched, as last reported in FILE: dds_eel_peer's {"matched":{"topic","writers","total"}}
# lines or a run log's {"event":"bus","topic","writers","matched_total"} events; 0 if none.
matched_total() {
  "$PY" - "$1" "$2" <<'PYEOF'
import json, sys
total = 0
try:
    for line in open(sys.argv[1]):
        try:
            e = json.loads(line)
        except ValueError:
            continue
        if not isinstance(e, dict):
            continue
        m = e.get("matched")
        if isinstance(m, dict) and m.get("topic") == sys.argv[2]:
            total = max(total, m["total"])
        if e.get("event") == "bus" and e.get("topic") == sys.argv[2]:
            total = max(total, e["matched_total"])
except FileNotFoundError:
    pass
print(total)
PYEOF
}
matched_above() { (($(matched_total "$1" "$2") > $3)); }

# write_matched FILE TOPIC CMD...: runs the writer CMD (anguilla publish, dds_malformed_writer,
# dds_stale_twist_writer: each takes --wait-file F and writes only once F exists) with a go file,
# and creates the file once the reader side (reporting in FILE, as matched_total reads it) has
# matched one more writer of TOPIC (its DDS name, rt/eel/cmd_vel): a volatile reader loses what
# is written before that (Fast DDS #2641), so no fixed settle time is trusted. Returns CMD's
# exit status.
write_matched() {
  local file=$1 topic=$2
  shift 2
  local before go
  before=$(matched_total "$file" "$topic")
  go=$(mktemp -u "$work/go.XXXXXX")
  "$@" --wait-file "$go" &
  local pid=$!
  wait_until 120 "the reader of $topic to match a new writer (reported in $file)" \
    matched_above "$file" "$topic" "$before"
  touch "$go"
  local rc=0
  wait "$pid" || rc=$?
  rm -f "$go"
  return $rc
}

# publish_matched FILE TOPIC ARGS...: `anguilla publish TOPIC ARGS...` through write_matched.
publish_matched() {
  local file=$1 topic=$2
  shift 2
  write_matched "$file" "$topic" "$ANGUILLA" publish "$topic" "$@" --wait-readers 1 --settle 0 \
    --timeout 120
}
