// BimanualCue's posture (bimanual_cue.hpp).
#include "domo/skills/bimanual_cue.hpp"

#include <algorithm>
#include <cmath>

namespace domo::skills {

namespace {
ArmVec angles(const robot::ArmCommand& c, const body::ArmModel& arm) noexcept {
  ArmVec q;
  for (std::size_t i = 0; i < body::kArmDof; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    q[k] = std::clamp(c.joints[i].angle, arm.lowerLimits()[k], arm.upperLimits()[k]);
  }
  return q;
}
}  // namespace

BimanualCuePlan planBimanualCue(control::BimanualServo& planner, const body::ArmModel& right,
                                const body::ArmModel& left, const ArmVec& q_r, const ArmVec& q_l, double heading,
                                double height, double width, double tolerance) noexcept {
  BimanualCuePlan plan;
  if (!q_r.allFinite() || !q_l.allFinite() || !std::isfinite(heading) || !std::isfinite(height) || !(width > 0.0) ||
      !std::isfinite(width))
    return plan;
  planner.reset();
  control::BimanualInput in;
  in.heading = heading;
  in.height = height;
  in.width = width;
  in.squeeze = false;  // the palms at x̂_r,l = x_d ∓ (width/2) t̂, no springs
  ArmVec qr = q_r, ql = q_l;
  bool reached = false;
  // The wrist point that puts the palm on x̂ depends on the hand's orientation, which the wrist aim
  // changes: iterate to the fixed point (ours: a few steps converge to well under a millimetre).
  for (int i = 0; i < 40; ++i) {
    const control::BimanualServo::Result r = planner.step(qr, ql, in, 0.1);
    if (!r.ok()) return plan;
    qr = angles(r.right.command, right);
    ql = angles(r.left.command, left);
    plan.targets = r.targets;
    reached = r.right.reached && r.left.reached;
  }
  planner.reset();
  const Vec3 pr = right.handPose(qr) * planner.palmPoint(body::Side::right);
  const Vec3 pl = left.handPose(ql) * planner.palmPoint(body::Side::left);
  plan.palm_error = std::max((pr - plan.targets.right_palm).norm(), (pl - plan.targets.left_palm).norm());
  plan.right_q = qr;
  plan.left_q = ql;
  plan.ok = reached && plan.palm_error <= tolerance;
  return plan;
}

}  // namespace domo::skills
