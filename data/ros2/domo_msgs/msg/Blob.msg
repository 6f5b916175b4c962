# Any other fixed-size libdomo port message: its C++ type name and its bytes (host byte order).
std_msgs/Header header
string type_name
uint8[] data
