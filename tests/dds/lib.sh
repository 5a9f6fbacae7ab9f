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
