# The mission executor's status, published on change, latched (topic /eel/mission/status,
# reliable, transient local: subscribe with durability transient_local to get the latest).
uint8 IDLE=0
uint8 RUNNING=1
uint8 PAUSED=2
uint8 SUCCEEDED=3
uint8 FAILED=4
uint8 ABORTED=5
std_msgs/Header header
string mission
uint32 step
string primitive
float64 progress
uint8 state
string last_error
