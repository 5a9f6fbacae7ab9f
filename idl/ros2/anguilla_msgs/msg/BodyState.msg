# The eel's estimated reduced state z = (g, p, r) and shape rate (topic /eel/state).
# Same layout as anguilla_msgs::msg::dds_::BodyState_ in idl/anguilla_msgs.idl, which
# states the conventions: pose of the middle link in the world frame (m, rad), body
# momentum in the middle link's body frame, joint angles phi1, phi2, phi4, phi5 (rad).
std_msgs/Header header
uint64 sequence_number
float64 x
float64 y
float64 theta
float64 px
float64 py
float64 ptheta
float64[] shape
float64[] shape_velocity
float64[] covariance
