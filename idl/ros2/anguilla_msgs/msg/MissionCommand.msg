# An operator command to the mission executor (topic /eel/mission/command, reliable).
# header.stamp must be recent (a stale command is rejected).
uint8 PAUSE=1
uint8 RESUME=2
uint8 ABORT=3
std_msgs/Header header
uint8 command
string reason
