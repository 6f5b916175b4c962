#pragma once
// PostureMove: a joint-space move of one arm to the posture on its goal wire while a skill raises it
// (TipUse brings the grasped object in front of the eyes with it; ours, an arm primitive like
// RetractArm). A minimum-jerk move from the measured posture when it takes the arm or the goal
// changes, then it holds the goal. The tick never allocates; a non-finite goal holds the arm.
#include <cstdint>

#include "domo/skills/arm_modules.hpp"
#include "domo/skills/body_modules.hpp"
#include "domo/skills/motor_module.hpp"

namespace domo::skills {

/// Where PostureMove goes ("PostureMove.<side>.Goal").
struct PostureGoal {
  bool valid = false;
  ArmVec q = ArmVec::Zero();   // rad, arm order
  std::uint32_t sequence = 0;  // a new sequence starts a new move
};

struct PostureMoveParams {
  double fixed_priority = 0.0;  // on the arm arbitrator: acts only when raised (ours)
  double stiffness = 0.7;       // Kps (ours)
  double stiffness_priority = 2.0;
  double max_speed = 0.8;           // rad/s (ours)
  double min_duration = 1.5;        // s
  double arrived_tolerance = 0.05;  // rad: arrived when every joint is this close after the move
  int period_ms = 10;
  void validate() const;
};

class PostureMove final : public ArmMotorModule {
 public:
  PostureMove(slate::Process& p, const BodyModules& body, body::Side side, const PostureMoveParams& params = {});
  slate::Wire<PostureGoal>& goal() noexcept { return *goal_wire_; }

 private:
  void update() noexcept;

  PostureMoveParams params_;
  slate::Wire<PostureGoal>* goal_wire_ = nullptr;
  slate::Reader<PostureGoal> goal_;
  std::uint32_t moving_to_ = 0;
};

}  // namespace domo::skills
