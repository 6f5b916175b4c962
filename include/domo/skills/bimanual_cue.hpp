#pragma once
// BimanualCue (thesis §10.2, Fig. 10-5; Appendix A 3: "Reaches with both arms to a person"): "raise both
// arms to signal the person to hand the box". The cue posture puts the palms facing each other on the
// arc of BimanualServo toward the person's azimuth θ_p, `width` apart (more than the box, ours), so
// the box can be put between them. It is planned from the measured posture by iterating BimanualServo's
// own targets without the squeeze (IK(x̂) with the wrists aimed along x_r − x_l), and reached by
// PostureMove on each arm (BimanualFixture raises them). Allocation-free.
#include "domo/control/bimanual_servo.hpp"

namespace domo::skills {

using ArmVec = body::ArmModel::ArmVec;

struct BimanualCuePlan {
  bool ok = false;
  ArmVec right_q = ArmVec::Zero();
  ArmVec left_q = ArmVec::Zero();
  control::BimanualTargets targets;
  double palm_error = 0.0;  // m: the larger distance of a planned palm from its target
};

/// The cue posture toward azimuth `heading` with the box centre at `height` and the palms `width`
/// apart, from the arms at q_r, q_l. `planner` is a BimanualServo used only for planning (it is reset).
/// ok when both palms end within `tolerance` of their targets with the IK inside the limits.
BimanualCuePlan planBimanualCue(control::BimanualServo& planner, const body::ArmModel& right,
                                const body::ArmModel& left, const ArmVec& q_r, const ArmVec& q_l, double heading,
                                double height, double width, double tolerance = 0.01) noexcept;

}  // namespace domo::skills
