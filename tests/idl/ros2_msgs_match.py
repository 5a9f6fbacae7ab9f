"""The ROS 2 .msg files of idl/ros2/anguilla_msgs describe the same wire layout as the
structs of idl/anguilla_msgs.idl: same members, same order, same types (constants aside).
Usage: ros2_msgs_match.py <top of the repository>"""
import pathlib
import re
import sys

top = pathlib.Path(sys.argv[1])
MSG_TO_IDL = {
    "std_msgs/Header": "std_msgs::msg::dds_::Header_",
    "float64": "double", "float64[]": "sequence<double>",
    "uint64": "uint64", "uint32": "uint32", "uint8": "uint8", "string": "string",
}

idl = (top / "idl/anguilla_msgs.idl").read_text()
idl = re.sub(r"//[^\n]*", "", idl)
structs = {name: [tuple(m.split()) for m in re.findall(r"^\s*([\w:<>]+\s+\w+)\s*;", body, re.M)]
           for name, body in re.findall(r"struct\s+(\w+)_\s*\{(.*?)\};", idl, re.S)}
errors = []
msgs = sorted((top / "idl/ros2/anguilla_msgs/msg").glob("*.msg"))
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
print(f"ok: {len(msgs)} .msg files match idl/anguilla_msgs.idl")
