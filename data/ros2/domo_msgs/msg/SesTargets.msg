# Sensory EgoSphere targets and features; libdomo port type ports::SesTargets (at most 32).
std_msgs/Header header
SesTarget[] targets
