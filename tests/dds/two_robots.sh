#!/usr/bin/env bash
# Two robots on one DDS domain, told apart by their names (the topic namespace):
# dds_eel_peer --name eel (state x = 1.5) and --name eel2 (x = -2.5, frames eel2/odom and
# eel2/base_link) run side by side.
#  - `anguilla echo --name eel2 state` receives only eel2's samples (every x is -2.5), and
#    "eel2/state", "/eel2/state", "rt/eel2/state" name the same topic; `echo state` (the
#    default name) receives only eel's;
#  - rt/tf is shared: both robots' transforms arrive on it, each with its own frames and x;
#  - `anguilla topics` lists both namespaces; `topics --name eel2` only rt/eel2/... and rt/tf;
#  - a command published with --name eel2 reaches eel2's CommandSubscriber and not eel's;
#  - a --name that is not a robot name, and a topic naming another robot than --name, fail
#    with the offending value in the message.
source "$(dirname "$0")/lib.sh"

# The peers run until stopped (stop_job), however long discovery takes here.
"$EEL_PEER" --name eel --x 1.5 --duration 600 >"$work/eel.out" &
eel=$!
watch "$eel" "dds_eel_peer --name eel"
"$EEL_PEER" --name eel2 --x -2.5 --odom-frame eel2/odom --base-frame eel2/base_link \
  --duration 600 >"$work/eel2.out" &
eel2=$!
watch "$eel2" "dds_eel_peer --name eel2"

# only_x FILE X: every JSON line of FILE (at least one) has x == X (pose: pose.position.x).
only_x() {
  "$PY" - "$@" <<'PYEOF'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
x = float(sys.argv[2])
xs = [m["x"] if "x" in m else m["pose"]["position"]["x"] for m in lines]
if not xs or any(v != x for v in xs):
    sys.exit(f"{sys.argv[1]}: expected only x = {x}, got {xs}")
PYEOF
}

"$ANGUILLA" echo --name eel2 state --json --count 30 --timeout 60 >"$work/eel2_state.recv" ||
  fail "echo --name eel2 state received too little"
only_x "$work/eel2_state.recv" -2.5 || fail "echo --name eel2 state saw another robot's samples"
echo "ok: echo --name eel2 state: 30 samples, all eel2's"
for topic in eel2/state /eel2/state rt/eel2/state; do
  "$ANGUILLA" echo "$topic" --json --count 10 --timeout 60 >"$work/named.recv" ||
    fail "echo $topic received too little"
  only_x "$work/named.recv" -2.5 || fail "echo $topic saw another robot's samples"
done
"$ANGUILLA" echo --name eel2 pose --json --count 10 --timeout 60 >"$work/eel2_pose.recv" ||
  fail "echo --name eel2 pose received too little"
only_x "$work/eel2_pose.recv" -2.5 || fail "echo --name eel2 pose saw another robot's samples"
"$ANGUILLA" echo state --json --count 30 --timeout 60 >"$work/eel_state.recv" ||
  fail "echo state received too little"
only_x "$work/eel_state.recv" 1.5 || fail "echo state (default name eel) saw eel2's samples"
echo "ok: eel2/state, /eel2/state, rt/eel2/state name eel2's topic; the default name is eel's"

# rt/tf is shared: read it until both robots' transforms came (each writer is matched on its
# own, one of them possibly seconds after the other on a loaded host), then check that nothing
# else came. Each round appends 200 samples (1 s of both robots at 100 Hz each).
tf_both() {
  "$ANGUILLA" echo tf --json --count 200 --timeout 60 >>"$work/tf.recv" || return 1
  "$PY" - "$work/tf.recv" <<'PYEOF'
import json, sys
seen = set()
for line in open(sys.argv[1]):
    for t in json.loads(line)["transforms"]:
        seen.add((t["header"]["frame_id"], t["child_frame_id"]))
print("frame pairs seen so far:", sorted(seen))
sys.exit(0 if {("odom", "base_link"), ("eel2/odom", "eel2/base_link")} <= seen else 1)
PYEOF
}
wait_until 60 "rt/tf to carry both robots' transforms" tf_both
"$PY" - "$work/tf.recv" <<'PYEOF' || fail "rt/tf does not carry both robots' transforms"
import json, sys
seen = {}
for line in open(sys.argv[1]):
    for t in json.loads(line)["transforms"]:
        key = (t["header"]["frame_id"], t["child_frame_id"])
        seen.setdefault(key, set()).add(t["transform"]["translation"]["x"])
want = {("odom", "base_link"): {1.5}, ("eel2/odom", "eel2/base_link"): {-2.5}}
if seen != want:
    sys.exit(f"got {seen}\nwant {want}")
print("ok: rt/tf carries odom -> base_link (eel) and eel2/odom -> eel2/base_link (eel2)")
PYEOF

# topics: discovery takes as long as it takes, so list again (1 s of discovery each) until the
# expected rows are there (bounded), then check; a timeout shows the last listing.
# written_topics_are FILE ARGS...: lists `anguilla topics --json --wait 1 ARGS...` into FILE;
# true once its written topics (writers > 0) are both robots' 6 and rt/tf with 2 writers.
written_topics_are() {
  local file=$1
  shift
  "$ANGUILLA" topics --json --wait 1 "$@" >"$file" || return 1
  "$PY" - "$file" <<'PYEOF'
import json, sys
every = {json.loads(l)["topic"]: json.loads(l)["writers"] for l in open(sys.argv[1]) if l.strip()}
suffixes = ["pose", "joint_states", "state", "odom", "mission/status", "safety"]
want_all = {f"rt/{r}/{s}": 1 for r in ("eel", "eel2") for s in suffixes} | {"rt/tf": 2}
got_all = {t: w for t, w in every.items() if w > 0}
if got_all != want_all:
    sys.exit(f"topics (written): got {got_all}\nwant {want_all}")
PYEOF
}
# lists_topic FILE TOPIC ARGS...: lists `anguilla topics --json --wait 1 ARGS...` into FILE;
# true once TOPIC is in it.
lists_topic() {
  local file=$1 topic=$2
  shift 2
  "$ANGUILLA" topics --json --wait 1 "$@" >"$file" || return 1
  grep -q "\"topic\":\"$topic\"" "$file" || { cat "$file"; return 1; }
}
wait_until 60 "anguilla topics to list both robots' written topics" \
  written_topics_are "$work/topics.json"
wait_until 60 "anguilla topics --name eel2 to list rt/eel2/state" \
  lists_topic "$work/topics_eel2.json" rt/eel2/state --name eel2
"$PY" - "$work/topics_eel2.json" <<'PYEOF' || fail "topics --name eel2 listing"
import json, sys
eel2 = {json.loads(l)["topic"]: json.loads(l)["writers"] for l in open(sys.argv[1]) if l.strip()}
if not all(t.startswith("rt/eel2/") or t == "rt/tf" for t in eel2):
    sys.exit(f"topics --name eel2: {sorted(eel2)}")
print(f"ok: topics lists both namespaces; --name eel2 lists {len(eel2)} topics, all rt/eel2/... or rt/tf")
PYEOF

# Written once eel2's reader reported it matched the writer (lib.sh write_matched): all 3 count.
write_matched "$work/eel2.out" rt/eel2/cmd_vel "$ANGUILLA" publish --name eel2 cmd_vel \
  '{"linear":{"x":0.125}}' --count 3 --rate 50 --wait-readers 1 --settle 0 --timeout 120 \
  >/dev/null || fail "publish --name eel2 cmd_vel"
stop_job "$eel" "dds_eel_peer --name eel"
stop_job "$eel2" "dds_eel_peer --name eel2"
"$PY" - "$work/eel.out" "$work/eel2.out" <<'PYEOF' || fail "cmd_vel reached the wrong robot"
import json, sys
def read(path):
    lines = [json.loads(l) for l in open(path) if l.strip()]
    counts = {c["topic"]: c["accepted"] for c in lines[-1]["counts"]}
    return [l["cmd_vel"] for l in lines if "cmd_vel" in l], counts
eel_cmds, eel_counts = read(sys.argv[1])
eel2_cmds, eel2_counts = read(sys.argv[2])
if eel_cmds or eel_counts.get("rt/eel/cmd_vel") != 0:
    sys.exit(f"eel got {eel_cmds}, counts {eel_counts}")
want = [{"forward": 0.125, "lateral": 0.0, "yaw_rate": 0.0}] * 3
if eel2_cmds != want or eel2_counts.get("rt/eel2/cmd_vel") != 3:
    sys.exit(f"eel2 got {eel2_cmds}, counts {eel2_counts}")
print("ok: publish --name eel2 cmd_vel reached eel2 (3 accepted on rt/eel2/cmd_vel), not eel")
PYEOF

if "$ANGUILLA" echo --name Eel2 state --count 1 --timeout 1 2>"$work/err.txt"; then
  fail "--name Eel2 accepted"
fi
grep -q "robot name 'Eel2' is not valid" "$work/err.txt" || fail "unclear error: $(cat "$work/err.txt")"
if "$ANGUILLA" echo --name eel2 eel/state --count 1 --timeout 1 2>"$work/err.txt"; then
  fail "topic eel/state with --name eel2 accepted"
fi
grep -q "topic 'eel/state' names robot 'eel' but --name is 'eel2'" "$work/err.txt" ||
  fail "unclear error: $(cat "$work/err.txt")"
if "$ANGUILLA" echo /eel-2/state --count 1 --timeout 1 2>"$work/err.txt"; then
  fail "robot eel-2 accepted"
fi
grep -q "topic '/eel-2/state': robot name 'eel-2' is not valid" "$work/err.txt" ||
  fail "unclear error: $(cat "$work/err.txt")"
echo "ok: a bad --name, a bad robot in a topic and a topic naming another robot are refused, naming the value"
