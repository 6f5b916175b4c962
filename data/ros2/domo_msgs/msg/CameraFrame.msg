# What is known of a camera frame without its pixels; libdomo port type ports::CameraFrameInfo.
# eye: 0 right, 1 left. camera_pose: T_W_C at capture.
std_msgs/Header header
int64 index
uint8 eye
uint32 width
uint32 height
float64 fx
float64 fy
float64 cx
float64 cy
geometry_msgs/Pose camera_pose
