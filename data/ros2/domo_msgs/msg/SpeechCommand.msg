# A recognised vocal request (thesis §8.1.4); libdomo port type ports::SpeechCommand.
std_msgs/Header header
string command
string text
float32 confidence
