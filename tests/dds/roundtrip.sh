#!/usr/bin/env bash
# Every topic type goes from one process to another and its values come back exactly.
#  1. `anguilla publish --print` -> `anguilla echo --json`, for all 9 topics, with awkward
#     values (0.1+0.2, 1e-300, DBL_MAX, -0.0, denormals, unicode, quotes, long sequences):
#     the JSON echo prints must equal the JSON of the sample sent, character for character
#     (doubles print with the shortest digits that read back to the same double).
#  2. dds_eel_peer's StatePublisher (the runtime path) -> `anguilla echo` on rt/eel/pose,
#     rt/eel/joint_states, rt/eel/state, rt/eel/odom, rt/tf: equal to the messages the peer
#     says it publishes; and odom and tf recomputed here, in Python, from the received
#     rt/eel/state and the peer's raw inputs (frames, quaternion, where each covariance entry
#     goes in ROS's 6x6 order, the planar variance), bit for bit.
#  3. A state whose covariance has the wrong size (99 entries for 4 joints): rt/eel/state is
#     still written, rt/eel/odom is not, and the peer logs why, naming the size.
source "$(dirname "$0")/lib.sh"

# check_topic TOPIC SAMPLE: echo takes the first sample of a publisher that writes SAMPLE
# until it is stopped (20 Hz), so that echo's reader matching it late (a best-effort or
# volatile reader loses what came before) costs time, never the sample.
check_topic() {
  local topic=$1 sample=$2
  local name=${topic//\//_}
  "$ANGUILLA" echo "$topic" --json --count 1 --timeout 60 >"$work/$name.recv" 2>"$work/$name.echo.err" &
  local echo_pid=$!
  "$ANGUILLA" publish "$topic" "$sample" --print --count 1000000 --rate 20 --wait-readers 1 \
    --settle 0 --timeout 60 >"$work/$name.sent" 2>"$work/$name.pub.err" &
  local pub_pid=$!
  wait "$echo_pid" ||
    fail "$topic: echo received nothing: $(cat "$work/$name.echo.err" "$work/$name.pub.err")"
  stop_job "$pub_pid" "the publisher of $topic"
  local sent recv
  sent=$(head -n 1 "$work/$name.sent")
  recv=$(cat "$work/$name.recv")
  [[ -n "$sent" ]] || fail "$topic: publisher printed nothing"
  [[ "$recv" == "$sent" ]] || fail "$topic: received
  $recv
differs from sent
  $sent"
  echo "ok: $topic round-trips exactly"
}

hdr='"header":{"stamp":{"sec":-2147483648,"nanosec":999999999},"frame_id":"world \"ω\" \\ /"}'
check_topic rt/eel/pose "{$hdr,\"pose\":{\"position\":{\"x\":0.30000000000000004,\"y\":-1e-300,\"z\":1.7976931348623157e308},\"orientation\":{\"x\":5e-324,\"y\":-0.0,\"z\":0.7071067811865476,\"w\":0.7071067811865475}}}"
check_topic rt/eel/joint_states "{$hdr,\"name\":[\"phi1\",\"phi2\",\"\",\"φ5 \\\"x\\\"\"],\"position\":[0.1,-0.2,3.141592653589793,1e-17],\"velocity\":[1e9,-1e-9],\"effort\":[]}"
check_topic rt/eel/state "{$hdr,\"sequence_number\":18446744073709551615,\"x\":1.0000000000000002,\"y\":-2.5,\"theta\":-3.141592653589793,\"px\":123456789.12345679,\"py\":-0.0,\"ptheta\":2.2250738585072014e-308,\"shape\":[0.5,0.25,0.125,0.0625],\"shape_velocity\":[-1.5,1.5,-1e-12,1e12],\"covariance\":[$(seq -s, 1 100)]}"
cov36="0.30000000000000004,-0.0,5e-324,1.7976931348623157e308,$(seq -s, 1 32)"
check_topic rt/eel/odom "{$hdr,\"child_frame_id\":\"base_link ω\",\"pose\":{\"pose\":{\"position\":{\"x\":-1e-300,\"y\":2.5,\"z\":-0.0},\"orientation\":{\"x\":0.0,\"y\":0.0,\"z\":0.479425538604203,\"w\":0.8775825618903728}},\"covariance\":[$cov36]},\"twist\":{\"twist\":{\"linear\":{\"x\":0.1,\"y\":-2.2250738585072014e-308,\"z\":0.0},\"angular\":{\"x\":0.0,\"y\":0.0,\"z\":-3.141592653589793}},\"covariance\":[$(seq -s, -35 0)]}}"
tf1="{$hdr,\"child_frame_id\":\"base_link\",\"transform\":{\"translation\":{\"x\":0.30000000000000004,\"y\":-0.0,\"z\":1e-310},\"rotation\":{\"x\":0.0,\"y\":0.0,\"z\":-0.7071067811865476,\"w\":0.7071067811865476}}}"
tf2='{"header":{"stamp":{"sec":7,"nanosec":1},"frame_id":"eel2/odom"},"child_frame_id":"eel2/base_link","transform":{"translation":{"x":1.7976931348623157e308},"rotation":{"w":1.0}}}'
check_topic rt/tf "{\"transforms\":[$tf1,$tf2]}"
check_topic rt/eel/mission/status "{$hdr,\"mission\":\"square ✓ \\\"lap\\\"\",\"step\":4294967295,\"primitive\":\"turn\",\"progress\":0.6666666666666666,\"state\":255,\"last_error\":\"line 3: \\\\n not a gait\"}"
check_topic rt/eel/cmd_vel '{"linear":{"x":0.1,"y":-0.30000000000000004,"z":1e-310},"angular":{"x":-0.0,"y":4.9e-324,"z":1.5707963267948966}}'
check_topic rt/eel/pose_fix "{$hdr,\"pose\":{\"position\":{\"x\":-12.75,\"y\":3.3333333333333335,\"z\":0.0},\"orientation\":{\"x\":0.0,\"y\":0.0,\"z\":0.0,\"w\":1.0}}}"
check_topic rt/eel/mission/command "{$hdr,\"command\":3,\"reason\":\"operator: stop ⏹\"}"

# 2. The runtime's StatePublisher, read by another process.
# The peer runs until stopped (stop_job), however long the five echoes take.
"$EEL_PEER" --print-state --rate 100 --duration 600 >"$work/peer.out" &
peer=$!
for topic in rt/eel/pose rt/eel/joint_states rt/eel/state rt/eel/odom rt/tf; do
  "$ANGUILLA" echo "$topic" --json --count 1 --timeout 60 >"$work/peer_${topic##*/}.recv" ||
    fail "$topic: nothing from the eel peer's StatePublisher"
done
stop_job "$peer" "dds_eel_peer --print-state"
"$PY" - "$work" <<'PYEOF' || fail "StatePublisher samples differ from what the peer published"
import json, struct, sys
work = sys.argv[1]

def same(a, b):
    """Exact equality: floats bit for bit (so -0.0 != 0.0), same JSON types."""
    if isinstance(a, float) or isinstance(b, float):
        return isinstance(a, float) and isinstance(b, float) and struct.pack("<d", a) == struct.pack("<d", b)
    if isinstance(a, dict):
        return isinstance(b, dict) and list(a) == list(b) and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return type(a) is type(b) and a == b

expected = json.loads(open(f"{work}/peer.out").readline())
received = {}
for topic in ("pose", "joint_states", "state", "odom", "tf"):
    got = received[topic] = json.loads(open(f"{work}/peer_{topic}.recv").read())
    want = expected[topic]
    if topic == "state":
        want["sequence_number"] = got["sequence_number"]  # counts up; everything else fixed
    if not same(got, want):
        sys.exit(f"{topic}: got {got}\n want {want}")
    print(f"ok: StatePublisher {'rt/tf' if topic == 'tf' else 'rt/eel/' + topic} round-trips exactly")

# Odometry and tf recomputed from the received BodyState_ and the peer's raw inputs.
import math
state, raw = received["state"], expected["sample"]
n = 6 + len(state["shape"])
assert len(state["covariance"]) == n * n
quaternion = {"x": 0.0, "y": 0.0, "z": math.sin(state["theta"] / 2), "w": math.cos(state["theta"] / 2)}
ros = {0: 0, 1: 1, 5: 2}  # ROS 6x6 row (x, y, z, roll, pitch, yaw) -> row of (x, y, theta)
def cov6(planar, stride):
    out = [0.0] * 36
    for i in (2, 3, 4):
        out[6 * i + i] = raw["planar_variance"]
    for i, a in ros.items():
        for j, b in ros.items():
            out[6 * i + j] = planar[stride * a + b]
    return out
header = {"stamp": state["header"]["stamp"], "frame_id": "odom"}
odom = {
    "header": header, "child_frame_id": "base_link",
    "pose": {"pose": {"position": {"x": state["x"], "y": state["y"], "z": 0.0},
                      "orientation": quaternion},
             "covariance": cov6(state["covariance"], n)},
    "twist": {"twist": {"linear": {"x": raw["vx"], "y": raw["vy"], "z": 0.0},
                        "angular": {"x": 0.0, "y": 0.0, "z": raw["omega"]}},
              "covariance": cov6(raw["body_velocity_covariance"], 3)},
}
if not same(received["odom"], odom):
    sys.exit(f"odom: got {received['odom']}\n recomputed {odom}")
tf = {"transforms": [{"header": header, "child_frame_id": "base_link",
                      "transform": {"translation": {"x": state["x"], "y": state["y"], "z": 0.0},
                                    "rotation": quaternion}}]}
if not same(received["tf"], tf):
    sys.exit(f"tf: got {received['tf']}\n recomputed {tf}")
print("ok: rt/eel/odom and rt/tf equal odometry recomputed from rt/eel/state, bit for bit")
PYEOF

# 3. A bad covariance size stops the odometry only, with a message naming the size.
"$EEL_PEER" --covariance-size 99 --duration 600 >/dev/null 2>"$work/bad.err" &
peer=$!
# rt/eel/odom is listened to from the start until state and tf samples came from the same
# StatePublisher (written in the same cycles as odometry would be): a window that lasts as long
# as this host needs for discovery and delivery, not a fixed one.
"$ANGUILLA" echo rt/eel/odom --json >"$work/bad_odom.recv" 2>"$work/bad_odom.err" &
odom_echo=$!
"$ANGUILLA" echo rt/eel/state --json --count 5 --timeout 60 >"$work/bad_state.recv" ||
  fail "rt/eel/state not written for a state with a bad covariance"
"$ANGUILLA" echo rt/tf --json --count 1 --timeout 60 >/dev/null || fail "rt/tf not written"
stop_job "$odom_echo" "echo rt/eel/odom"
[[ ! -s "$work/bad_odom.recv" ]] || fail "rt/eel/odom written for a covariance of 99 entries"
stop_job "$peer" "dds_eel_peer --covariance-size 99"
grep -q "odometry not written (1 states so far): EelStateSample.covariance has 99 entries; expected 0 or (6 + 4)^2 = 100" "$work/bad.err" ||
  fail "no clear log for the bad covariance: $(head -3 "$work/bad.err")"
echo "ok: a 99-entry covariance: state and tf written, odom not, logged: $(grep -m1 -o 'EelStateSample.*' "$work/bad.err")"
