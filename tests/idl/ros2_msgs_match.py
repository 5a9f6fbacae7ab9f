"""The ROS 2 .msg files of idl/ros2/anguilla_msgs describe the same wire layout as the
structs of idl/anguilla_msgs.idl: same members, same order, same types (constants aside),
and both hold exactly BodyState, MissionCommand, MissionStatus and SafetyStatus.
Usage: ros2_msgs_match.py <top of the repository>"""
import pathlib
import re
import sys

top = pathlib.Path(sys.argv[1])
MSG_TO_IDL = {
    "std_msgs/Header": "std_msgs::msg::dds_::Header_",
    "float64": "double", "float64[]": "sequence<double>",
    "uint64": "uint64", "uint32": "uint32", "uint8": "uint8", "string": "string",
    "string[]": "sequence<string>", "bool": "boolean",
}

idl = (top / "idl/anguilla_msgs.idl").read_text()
idl = re.sub(r"//[^\n]*", "", idl)
structs = {name: [tuple(m.split()) for m in re.findall(r"^\s*([\w:<>]+\s+\w+)\s*;", body, re.M)]
           for name, body in re.findall(r"struct\s+(\w+)_\s*\{(.*?)\};", idl, re.S)}
# Exactly these messages, so that a moved folder or a renamed struct cannot make the
# comparison below vacuous (zero files and zero structs would "match").
EXPECTED = ["BodyState", "MissionCommand", "MissionStatus", "SafetyStatus"]
errors = []
msgs = sorted((top / "idl/ros2/anguilla_msgs/msg").glob("*.msg"))
if [m.stem for m in msgs] != EXPECTED:
    errors.append(f".msg files {[m.stem for m in msgs]}, expected {EXPECTED}")
if sorted(structs) != EXPECTED:
    errors.append(f"idl/anguilla_msgs.idl structs {sorted(structs)}, expected {EXPECTED}_")
if any(not fields for fields in structs.values()):
    errors.append(f"a struct with no members was parsed: {structs}")
for msg in msgs:
    fields = []
    for line in msg.read_text().splitlines():
        line = line.split("#")[0].strip()
        if not line or "=" in line:  # comment, blank or constant
            continue
        msg_type, name = line.split()
        fields.append((MSG_TO_IDL.get(msg_type, "?" + msg_type), name))
    if fields != structs.get(msg.stem):
        errors.append(f"{msg.name}: {fields}\n  idl {msg.stem}_: {structs.get(msg.stem)}")
if sorted(structs) != sorted(m.stem for m in msgs):
    errors.append(f"idl structs {sorted(structs)} vs .msg files {[m.stem for m in msgs]}")
if errors:
    sys.exit("\n".join(errors))
print(f"ok: the {len(msgs)} .msg files {EXPECTED} match idl/anguilla_msgs.idl")
