# The safety supervisor's state, published on change, latched (topic /eel/safety, reliable,
# transient local: subscribe with durability transient_local to get the latest).
# reasons: the stop reasons when STOPPED, the degradations when DEGRADED, empty when OK.
uint8 OK=0
uint8 DEGRADED=1
uint8 STOPPED=2
std_msgs/Header header
uint8 state
string[] reasons
float64 since
uint32 stops
uint32 recoveries
bool recovering
