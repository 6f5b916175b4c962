# Per-joint commands to Domo's DSP layer (thesis §5.1, Eq. 4.4); libdomo port type ports::JointCommands.
# Every array has one entry per name. mode: 0 angle (Eq. 4.4 with stiffness and bias), 1 zero force.
std_msgs/Header header
string[] name
float64[] angle
float64[] stiffness
float64[] bias_torque
uint8[] mode
