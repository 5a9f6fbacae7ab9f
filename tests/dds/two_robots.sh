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

"$EEL_PEER" --name eel --x 1.5 --duration 60 >"$work/eel.out" &
eel=$!
"$EEL_PEER" --name eel2 --x -2.5 --odom-frame eel2/odom --base-frame eel2/base_link \
  --duration 60 >"$work/eel2.out" &
eel2=$!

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

"$ANGUILLA" echo --name eel2 state --json --count 30 --timeout 10 >"$work/eel2_state.recv" ||
  fail "echo --name eel2 state received too little"
only_x "$work/eel2_state.recv" -2.5 || fail "echo --name eel2 state saw another robot's samples"
echo "ok: echo --name eel2 state: 30 samples, all eel2's"
for topic in eel2/state /eel2/state rt/eel2/state; do
  "$ANGUILLA" echo "$topic" --json --count 10 --timeout 10 >"$work/named.recv" ||
    fail "echo $topic received too little"
  only_x "$work/named.recv" -2.5 || fail "echo $topic saw another robot's samples"
done
"$ANGUILLA" echo --name eel2 pose --json --count 10 --timeout 10 >"$work/eel2_pose.recv" ||
  fail "echo --name eel2 pose received too little"
only_x "$work/eel2_pose.recv" -2.5 || fail "echo --name eel2 pose saw another robot's samples"
"$ANGUILLA" echo state --json --count 30 --timeout 10 >"$work/eel_state.recv" ||
  fail "echo state received too little"
only_x "$work/eel_state.recv" 1.5 || fail "echo state (default name eel) saw eel2's samples"
echo "ok: eel2/state, /eel2/state, rt/eel2/state name eel2's topic; the default name is eel's"

# 600 samples (3 s of both robots at 100 Hz each): longer than the two writers' discovery
# can lag one another on a loaded host (60, 0.3 s, once held only the first robot's).
"$ANGUILLA" echo tf --json --count 600 --timeout 10 >"$work/tf.recv" || fail "echo tf received too little"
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

"$ANGUILLA" topics --json --wait 2 >"$work/topics.json"
"$ANGUILLA" topics --json --wait 2 --name eel2 >"$work/topics_eel2.json"
"$PY" - "$work/topics.json" "$work/topics_eel2.json" <<'PYEOF' || fail "topics listing"
import json, sys
def topics(path):
    return {json.loads(l)["topic"]: json.loads(l)["writers"] for l in open(path) if l.strip()}
every, eel2 = topics(sys.argv[1]), topics(sys.argv[2])
suffixes = ["pose", "joint_states", "state", "odom", "mission/status", "safety"]
want_all = {f"rt/{r}/{s}": 1 for r in ("eel", "eel2") for s in suffixes} | {"rt/tf": 2}
got_all = {t: w for t, w in every.items() if w > 0}
if got_all != want_all:
    sys.exit(f"topics (written): got {got_all}\nwant {want_all}")
if not all(t.startswith("rt/eel2/") or t == "rt/tf" for t in eel2) or "rt/eel2/state" not in eel2:
    sys.exit(f"topics --name eel2: {sorted(eel2)}")
print(f"ok: topics lists both namespaces; --name eel2 lists {len(eel2)} topics, all rt/eel2/... or rt/tf")
PYEOF

"$ANGUILLA" publish --name eel2 cmd_vel '{"linear":{"x":0.125}}' --count 3 --rate 50 \
  --wait-readers 1 --linger 0.5 >/dev/null || fail "publish --name eel2 cmd_vel"
stop_job "$eel"
stop_job "$eel2"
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
