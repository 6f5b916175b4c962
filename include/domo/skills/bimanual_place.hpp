#pragma once
// BimanualPlace (thesis §10.2, Fig. 10-5 Success; Appendix A 5: "Lowers an object grasped between two
// hands onto a table"): "Upon VocalRequest, lower the box onto a nearby table if it is present", then
// the arms are retracted. Driven by BimanualFixture's Success stage through BimanualServo's goal: the
// box height z_b descends at `speed` from where the box is (as CompliantLower's descending target,
// §7.4) until the surface is felt — the measured box centre (forward kinematics of the measured joints)
// stays more than `contact_lag` above the descending z_b and stops descending while the arms can reach
// their targets, for `contact_time` — then z_b is held there and the palms open by `open_width`
// (measured; at most `open_time`); the caller then relinquishes the arms
// (RetractArm). Past `max_descent` without a surface: no_surface. Allocation-free.
#include <cstdint>

#include "domo/skills/bimanual_servo_module.hpp"

namespace domo::skills {

struct BimanualPlaceParams {
  double speed = 0.05;         // m/s of the descending z_b (ours)
  double contact_lag = 0.03;   // m the box stays above z_b when the surface holds it (ours)
  double stall_speed = 0.015;  // m/s: the box descends slower than this (ours)
  double contact_time = 0.15;  // s both must last (ours)
  double max_descent = 0.40;   // m (ours)
  double open_width = 0.06;    // m the palms open (measured) before the arms are let go (ours)
  double open_time = 2.0;      // s at most for that (ours)
  void validate() const;
};

class BimanualPlace {
 public:
  enum class Phase : std::uint8_t { idle, lowering, opening, placed, no_surface };

  explicit BimanualPlace(const BimanualPlaceParams& params = {});

  /// Starts lowering from the box's measured centre height.
  void start(double t, double box_z) noexcept;
  /// One step with the servo's status: the goal to write on "BimanualServo.Goal".
  BimanualGoal step(double t, const BimanualServoStatus& s) noexcept;
  void reset() noexcept { phase_ = Phase::idle; }

  Phase phase() const noexcept { return phase_; }
  /// Process time the surface was felt (−1: not yet) and the box height then.
  double contactTime() const noexcept { return contact_at_; }
  double contactHeight() const noexcept { return contact_z_; }
  const BimanualPlaceParams& params() const noexcept { return p_; }

 private:
  BimanualPlaceParams p_;
  Phase phase_ = Phase::idle;
  double start_t_ = 0.0, start_z_ = 0.0, goal_z_ = 0.0;
  double last_t_ = 0.0, last_z_ = 0.0, speed_ = 0.0;
  double felt_since_ = -1.0, contact_at_ = -1.0, contact_z_ = 0.0, open_since_ = -1.0, opened_from_ = 0.0;
};
const char* toString(BimanualPlace::Phase p) noexcept;

}  // namespace domo::skills
