# The stage of a manual skill (thesis Fig. 5-5); libdomo port type ports::SkillStatus.
# outcome: 0 running, 1 succeeded, 2 failed.
std_msgs/Header header
string skill
string stage
uint8 stage_index
bool active
uint8 outcome
