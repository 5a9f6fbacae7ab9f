# Helpers shared by the DDS test scripts (sourced). Every script runs inside in_netns.sh.
# The binaries come from the environment, set by CTest (tests/dds/CMakeLists.txt):
#   ANGUILLA     the anguilla command
#   EEL_PEER     dds_eel_peer (the eel side: state publisher + validated commands)
#   MALFORMED    dds_malformed_writer
#   STALE_TWIST  dds_stale_twist_writer
set -euo pipefail
: "${ANGUILLA:?}" "${EEL_PEER:?}"
# The tests choose their domain ids themselves, whatever the calling shell exports.
unset ANGUILLA_DDS_DOMAIN ROS_DOMAIN_ID
PY=/usr/bin/python3
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT

# fail MESSAGE: ends the test. A script that defines fail_context (e.g. the tail of its robot's
# stderr and log) gets it printed first, whichever check failed, a wait_until's bound included.
fail() {
  if [[ -z ${failing:-} ]] && declare -F fail_context >/dev/null; then
    failing=1  # a failure inside it must not recurse
    fail_context >&2 || true
  fi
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

# running PID: whether the process is alive (an exited child not reaped yet is not).
running() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  stat=${stat##*) }
  [[ ${stat%% *} != Z ]]
}
not() { ! "$@"; }

# watch PID WHAT: the background job PID (the robot, a peer) must run until the script ends it
# (stop_job, wait_exit): every wait_until fails at once, naming WHAT and its exit status, if it
# exited meanwhile, instead of waiting out its bound for an event that cannot come (e.g. a
# robot that did not start because build/bin/anguilla was being relinked).
declare -A watched=()
watch() { watched[$1]=$2; }
unwatch() { unset "watched[$1]"; }
check_watched() {  # check_watched WHAT: fails if a watched job exited (while waiting for WHAT)
  local pid rc
  for pid in "${!watched[@]}"; do
    running "$pid" && continue
    rc=0
    wait "$pid" 2>/dev/null || rc=$?
    fail "${watched[$pid]} exited (status $rc) while the test waited for $1"
  done
}

# stop_job PID [WHAT]: ends a background job of this script, which must still be running (a
# peer that died early fails the test here, naming WHAT), and reaps it. So a peer never gets a
# fixed lifetime (--duration 600): the script ends it once it is done with it.
stop_job() {
  unwatch "$1"
  kill "$1" 2>/dev/null || fail "${2:-job $1} had already exited before the test was done with it"
  wait "$1" 2>/dev/null || true
}

# wait_exit PID SECONDS WHAT: waits at most SECONDS for the background job PID to end (else the
# test fails naming WHAT) and returns its exit status.
wait_exit() {
  unwatch "$1"
  wait_until "$2" "$3 to exit" not running "$1"
  local rc=0
  wait "$1" || rc=$?
  return $rc
}

# wait_until SECONDS WHAT CMD...: runs CMD every 0.2 s until it succeeds; if SECONDS pass first,
# the test fails naming WHAT, with what the last try of CMD printed (stdout and stderr). Every
# wait for an event goes through it (never a bare sleep), with a generous bound (60-120 s):
# on a fast machine it costs nothing, on a loaded one it waits as long as the event takes.
wait_until() {
  local seconds=$1 what=$2
  shift 2
  local deadline=$((SECONDS + seconds)) out
  out=$(mktemp "$work/wait.XXXXXX")
  until "$@" >"$out" 2>&1; do
    check_watched "$what"
    if ((SECONDS >= deadline)); then
      echo "--- the last check ($*) said:" >&2
      tail -40 "$out" >&2
      fail "waited ${seconds} s for $what"
    fi
    sleep 0.2
  done
  rm -f "$out"
}

# log_shows FILE PY_CONDITION: whether the JSON lines of FILE (a run log), as the list `ev`,
# satisfy the Python condition (`json`, `math` imported); a line still being written is skipped.
# With wait_until: wait_until 60 "a period in the log" log_shows "$log" "any(...)".
log_shows() {
  "$PY" - "$1" "$2" <<'PYEOF'
import json, math, sys
ev = []
try:
    for line in open(sys.argv[1]):
        try:
            ev.append(json.loads(line))
        except ValueError:
            pass
except FileNotFoundError:
    pass
sys.exit(0 if eval(sys.argv[2]) else 1)
PYEOF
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
  watch "$pid" "the writer $1 (on $topic)"
  wait_until 120 "the reader of $topic to match a new writer (reported in $file)" \
    matched_above "$file" "$topic" "$before"
  unwatch "$pid"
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
