#!/usr/bin/env bash
# `anguilla topics` and `anguilla echo` as an operator uses them:
#  - topics lists every topic of a running eel (dds_eel_peer), with its DDS type name and
#    how many writers and readers it has (7 topics written, 3 read by the peer);
#  - echo's text form prints "field.path: value" lines separated by "---";
#  - an unknown topic, and a sample with a field its type lacks, fail with a clear message;
#  - the domain id separates buses: an eel on domain 7 is seen with --domain 7,
#    ANGUILLA_DDS_DOMAIN=7 or ROS_DOMAIN_ID=7 only (ANGUILLA_DDS_DOMAIN wins over
#    ROS_DOMAIN_ID); an out-of-range ROS_DOMAIN_ID is refused.
# Discovery takes as long as it takes: a listing that must show something is taken again
# (1 s of discovery each) until it does, within a bound; only "must not see" listings use a
# fixed window, taken once the same bus was seen from another domain setting.
source "$(dirname "$0")/lib.sh"

# The peer runs until stopped (stop_job), however long the checks take here.
"$EEL_PEER" --duration 600 --status '{"mission":"cli","state":1}' >/dev/null &
peer=$!
watch "$peer" "dds_eel_peer"
# eel_topics_listed FILE: `topics --json` into FILE; true once it is the eel's 10 topics with
# their types and writer/reader counts.
eel_topics_listed() {
  "$ANGUILLA" topics --json --wait 1 >"$1" || return 1
  "$PY" - "$1" <<'PYEOF'
import json, sys
rows = {r["topic"]: r for r in map(json.loads, open(sys.argv[1]))}
want = {
    "rt/eel/pose": ("geometry_msgs::msg::dds_::PoseStamped_", 1, 0),
    "rt/eel/joint_states": ("sensor_msgs::msg::dds_::JointState_", 1, 0),
    "rt/eel/state": ("anguilla_msgs::msg::dds_::BodyState_", 1, 0),
    "rt/eel/odom": ("nav_msgs::msg::dds_::Odometry_", 1, 0),
    "rt/tf": ("tf2_msgs::msg::dds_::TFMessage_", 1, 0),
    "rt/eel/mission/status": ("anguilla_msgs::msg::dds_::MissionStatus_", 1, 0),
    "rt/eel/safety": ("anguilla_msgs::msg::dds_::SafetyStatus_", 1, 0),
    "rt/eel/cmd_vel": ("geometry_msgs::msg::dds_::Twist_", 0, 1),
    "rt/eel/pose_fix": ("geometry_msgs::msg::dds_::PoseStamped_", 0, 1),
    "rt/eel/mission/command": ("anguilla_msgs::msg::dds_::MissionCommand_", 0, 1),
}
got = {t: (r["type"], r["writers"], r["readers"]) for t, r in rows.items()}
if got != want:
    sys.exit(f"got {got}\nwant {want}")
PYEOF
}
wait_until 60 "anguilla topics --json to list the eel's 10 topics with types and counts" \
  eel_topics_listed "$work/topics.json"
echo "ok: topics lists the eel's 10 topics with types and writer/reader counts"
# state_in_table: the table form lists rt/eel/state, 1 writer, 0 readers, its type.
state_in_table() {
  "$ANGUILLA" topics --wait 1 >"$work/topics.txt" || return 1
  grep -q "^rt/eel/state .*1 .*0 .*anguilla_msgs::msg::dds_::BodyState_" "$work/topics.txt" ||
    { cat "$work/topics.txt"; return 1; }
}
wait_until 60 "anguilla topics (table) to list rt/eel/state" state_in_table

"$ANGUILLA" echo eel/state --count 2 --timeout 60 >"$work/echo.txt" || fail "echo eel/state: no 2 samples"
[[ $(grep -c '^---$' "$work/echo.txt") -eq 2 ]] || fail "echo text: expected 2 samples: $(head "$work/echo.txt")"
grep -q '^header.frame_id: "world"$' "$work/echo.txt" || fail "echo text has no header.frame_id line"
grep -q '^shape: \[0.5,-0.25,' "$work/echo.txt" || fail "echo text has no shape line"
echo "ok: echo text form"

# Refused before any waiting (the --timeout never runs out here).
if "$ANGUILLA" echo eel/posse --count 1 --timeout 1 2>"$work/err.txt"; then fail "unknown topic accepted"; fi
grep -q "unknown topic 'eel/posse'" "$work/err.txt" || fail "unclear error: $(cat "$work/err.txt")"
if "$ANGUILLA" publish eel/cmd_vel '{"linear":{"w":1}}' 2>"$work/err.txt"; then fail "bad field accepted"; fi
grep -q "linear: unknown field 'w'" "$work/err.txt" || fail "unclear error: $(cat "$work/err.txt")"
echo "ok: clear errors for an unknown topic and a field the type lacks"
stop_job "$peer" "dds_eel_peer"

"$EEL_PEER" --domain 7 --duration 600 >/dev/null &
peer=$!
watch "$peer" "dds_eel_peer --domain 7"
"$ANGUILLA" echo eel/state --domain 7 --count 1 --timeout 60 >/dev/null || fail "nothing on domain 7"
# sees_eel FILE [VAR=value ...]: `topics --json` (in that environment) into FILE; true once it
# lists rt/eel/state.
sees_eel() {
  local file=$1
  shift
  env "$@" "$ANGUILLA" topics --json --wait 1 >"$file" || return 1
  grep -q '"rt/eel/state"' "$file" || { cat "$file"; return 1; }
}
wait_until 60 "ANGUILLA_DDS_DOMAIN=7 to see the eel of domain 7" \
  sees_eel "$work/topics7.json" ANGUILLA_DDS_DOMAIN=7
wait_until 60 "ROS_DOMAIN_ID=7 to see the eel of domain 7" \
  sees_eel "$work/topics_ros7.json" ROS_DOMAIN_ID=7
# The eel is there and found from domain 7 just now: these windows see nothing of it.
"$ANGUILLA" topics --json --wait 1.5 >"$work/topics0.json"
[[ ! -s "$work/topics0.json" ]] || fail "domain 0 sees the eel of domain 7: $(cat "$work/topics0.json")"
ROS_DOMAIN_ID=7 ANGUILLA_DDS_DOMAIN=0 "$ANGUILLA" topics --json --wait 1.5 >"$work/topics_ros7_anguilla0.json"
[[ ! -s "$work/topics_ros7_anguilla0.json" ]] ||
  fail "ROS_DOMAIN_ID took precedence over ANGUILLA_DDS_DOMAIN: $(cat "$work/topics_ros7_anguilla0.json")"
if ROS_DOMAIN_ID=400 "$ANGUILLA" topics --wait 0.1 2>"$work/err.txt"; then fail "ROS_DOMAIN_ID=400 accepted"; fi
echo "ok: domain id (option, ANGUILLA_DDS_DOMAIN, else ROS_DOMAIN_ID) separates buses"
stop_job "$peer" "dds_eel_peer --domain 7"
