# An operator command to the mission executor (topic /eel/mission/command, reliable).
# RECOVER: after a safe stop, reset the drives' faults and re-enable them (anguilla recover).
# header.stamp must be recent (a stale command is rejected).
uint8 PAUSE=1
uint8 RESUME=2
uint8 ABORT=3
uint8 RECOVER=4
std_msgs/Header header
uint8 command
string reason
