#!/usr/bin/env bash
# Malformed, NaN, out-of-range (including nanosec >= 1e9 and a 300-byte reason), stale and
# unknown commands are rejected and counted, and
# never reach the handler; good ones do. dds_eel_peer runs bus::CommandSubscriber and
# prints every sample its handlers receive, then the counts per topic and reason.
# The checked topics are reliable (cmd_vel, mission command), so counts are exact.
source "$(dirname "$0")/lib.sh"
: "${MALFORMED:?}"

"$EEL_PEER" --duration 600 >"$work/peer.out" 2>"$work/peer.err" &
peer=$!
watch "$peer" "dds_eel_peer"
# Each publish writes once the peer's reader has matched it (lib.sh publish_matched).
pub() { publish_matched "$work/peer.out" "$@" --rate 50 >/dev/null; }

pub rt/eel/cmd_vel '{"linear":{"x":0.25},"angular":{"z":-0.5}}' --count 2
pub rt/eel/cmd_vel '{"linear":{"x":"nan"}}' --count 3
pub rt/eel/cmd_vel '{"angular":{"z":"-inf"}}' --count 1
pub rt/eel/cmd_vel '{"linear":{"x":50}}' --count 2
pub rt/eel/cmd_vel '{"linear":{"z":0.5}}' --count 1
pub rt/eel/mission/command '{"command":3,"reason":"good abort"}' --stamp-now --count 1
pub rt/eel/mission/command '{"command":7}' --stamp-now --count 2
pub rt/eel/mission/command '{"command":1,"header":{"stamp":{"sec":1000000000}}}' --count 1
pub rt/eel/mission/command '{"command":1}' --count 1
# nanosec >= 1e9: 3 s old, but 2.999 s of nanosec would make it look fresh.
pub rt/eel/mission/command "{\"command\":1,\"header\":{\"stamp\":{\"sec\":$(($(date +%s) - 3)),\"nanosec\":2999000000}}}" --count 1
pub rt/eel/mission/command "{\"command\":3,\"reason\":\"$(printf 'x%.0s' $(seq 300))\"}" --stamp-now --count 1
write_matched "$work/peer.out" rt/eel/mission/command "$MALFORMED" --count 4 --wait-readers 1
pub rt/eel/pose_fix '{"header":{"frame_id":"world"},"pose":{"position":{"x":"nan"},"orientation":{"w":1}}}' --stamp-now --count 20
pub rt/eel/pose_fix '{"header":{"frame_id":"world"},"pose":{"position":{"x":1.5,"y":-2},"orientation":{"z":0.7071067811865476,"w":0.7071067811865476}}}' --stamp-now --count 20
unwatch "$peer"
kill -TERM "$peer" 2>/dev/null || true
wait "$peer" 2>/dev/null || true
grep -q '"counts"' "$work/peer.out" || fail "peer printed no counts: $(cat "$work/peer.err")"

"$PY" - "$work/peer.out" <<'PYEOF' || { cat "$work/peer.out" "$work/peer.err" >&2; fail "rejection counts"; }
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
counts = {c["topic"]: c for c in lines[-1]["counts"]}
handled = lines[:-1]
errors = []
def expect(topic, want, reason=None):
    c = counts[topic]
    got = c["accepted"] if reason is None else c["rejected"][reason]
    if not want(got):
        errors.append(f"{topic} {reason or 'accepted'} = {got}")
r = lambda n: (lambda got: got == n)
expect("rt/eel/cmd_vel", r(2))
expect("rt/eel/cmd_vel", r(4), "not_finite")
expect("rt/eel/cmd_vel", r(3), "out_of_range")
expect("rt/eel/mission/command", r(1))
expect("rt/eel/mission/command", r(2), "unknown_command")
expect("rt/eel/mission/command", r(2), "stale")
expect("rt/eel/mission/command", r(2), "out_of_range")  # nanosec >= 1e9, long reason
expect("rt/eel/mission/command", r(4), "malformed")
expect("rt/eel/pose_fix", lambda n: n >= 1)               # best effort: at least one
expect("rt/eel/pose_fix", lambda n: n >= 1, "not_finite")
cmd = [h["cmd_vel"] for h in handled if "cmd_vel" in h]
if cmd != [{"forward": 0.25, "lateral": 0.0, "yaw_rate": -0.5}] * 2:
    errors.append(f"cmd_vel handler got {cmd}")
mc = [h["mission_command"] for h in handled if "mission_command" in h]
if mc != [{"kind": 3, "reason": "good abort"}]:
    errors.append(f"mission command handler got {mc}")
fixes = [h["pose_fix"] for h in handled if "pose_fix" in h]
if not fixes or any(abs(f["x"] - 1.5) > 0 or abs(f["y"] + 2) > 0 or abs(f["theta"] - 1.5707963267948966) > 1e-12 for f in fixes):
    errors.append(f"pose_fix handler got {fixes[:3]}")
if errors:
    sys.exit("\n".join(errors))
print("ok: counts", json.dumps(lines[-1]))
PYEOF
grep -q "rejected (not_finite" "$work/peer.err" || fail "no logged rejection reason in: $(head -5 "$work/peer.err")"
grep -q "MissionCommand_ sample rejected (malformed" "$work/peer.err" || fail "malformed payloads not logged"
echo "ok: rejections logged, e.g.: $(grep -m1 'rejected (not_finite' "$work/peer.err")"
echo "ok: $(grep -m1 'rejected (malformed' "$work/peer.err")"
