// BimanualServo (thesis §10.2.1, Fig. 10-6).
#include "domo/control/bimanual_servo.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/body/kinematics.hpp"
#include "domo/control/virtual_spring.hpp"

namespace domo::control {

Vec3 palmContactPoint(const body::RobotModel& model, body::Side side) {
  const std::string palm_name = std::string(body::sideName(side)) + "_palm";
  const int palm = model.linkIndex(palm_name);
  const body::LinkInfo& link = model.link(palm);
  const body::CollisionShape* box = nullptr;
  for (const body::CollisionShape& c : link.collisions) {
    if (c.type == body::CollisionShape::Type::box) {
      box = &c;
      break;
    }
  }
  if (!box)
    throw std::invalid_argument("palmContactPoint: link '" + palm_name + "' of '" + model.source() +
                                "' has no collision box");
  body::RobotData data(model);
  body::forwardKinematics(model, data, VecX::Zero(static_cast<Eigen::Index>(body::kJointCount)));
  const Iso3 T_H_palm = body::linkPose(data, model.armChain(side).tip_link).inverse() * body::linkPose(data, palm);
  const Iso3 T_H_box = T_H_palm * box->origin;
  // half the box's extent along x_H
  double half = 0.0;
  for (int i = 0; i < 3; ++i) half += 0.5 * std::abs(T_H_box.linear()(0, i)) * box->size[i];
  return T_H_box.translation() + half * Vec3::UnitX();
}

BimanualServo::BimanualServo(const body::RobotModel& model, const kinematics::SwivelIK& right_ik,
                             const kinematics::SwivelIK& left_ik, const kinematics::CanonicalPostures& right_postures,
                             const kinematics::CanonicalPostures& left_postures, const BimanualServoParams& params)
    : ik_{&right_ik, &left_ik},
      swivel_{kinematics::CanonicalSwivel(right_postures, params.swivel),
              kinematics::CanonicalSwivel(left_postures, params.swivel)},
      aim_{kinematics::WristAim(right_ik.arm()), kinematics::WristAim(left_ik.arm())},
      palm_H_{palmContactPoint(model, body::Side::right), palmContactPoint(model, body::Side::left)},
      p_(params) {
  if (right_ik.arm().side() != body::Side::right || left_ik.arm().side() != body::Side::left ||
      right_postures.side() != body::Side::right || left_postures.side() != body::Side::left) {
    throw std::invalid_argument("BimanualServo: pass the right arm's IK and postures first, then the left's");
  }
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!pos(p_.radius) || !std::isfinite(p_.height) || !(p_.squeeze_gain >= 0.0) || !std::isfinite(p_.squeeze_gain) ||
      !(p_.sigma >= 0.0) || !std::isfinite(p_.sigma) || !(p_.stiffness >= 0.0 && p_.stiffness <= 1.0) ||
      !pos(p_.max_heading) || !pos(p_.min_width) || !(p_.max_width >= p_.min_width) || !std::isfinite(p_.max_width) ||
      !(p_.max_box_error >= 0.0) || !std::isfinite(p_.max_box_error)) {
    throw std::invalid_argument(
        "BimanualServoParams: radius, widths, max_heading > 0; gains, max_box_error >= 0; stiffness in [0, 1]");
  }
}

void BimanualServo::reset() noexcept {
  for (auto& s : swivel_) s.reset();
}

BimanualServo::ArmResult BimanualServo::arm(std::size_t s, const ArmVec& q, const Vec3& palm_target,
                                            const Vec3& palm_normal_dir, const Vec3& force, double dt) noexcept {
  ArmResult r;
  const kinematics::SwivelIK& ik = *ik_[s];
  const body::ArmModel& model = ik.arm();
  const Iso3 T_W_H = model.handPose(q);
  r.palm = T_W_H * palm_H_[s];
  // the IK places the wrist centre; put it where the palm point lands on x̂ with the hand as it is
  const Vec3 wrist_target = palm_target - T_W_H.linear() * palm_H_[s];
  const kinematics::CanonicalSwivel::Result phi = swivel_[s].update(wrist_target, dt);
  r.ik = ik.solveWithinLimits(wrist_target, phi.phi, q.tail<2>(), q);
  r.reached = r.ik.ok();
  ArmVec q_cmd = r.reached ? r.ik.q : q;
  // wrists keep the palm normals on x_r − x_l (§10.2.1)
  r.wrist = aim_[s].aim(q_cmd, kinematics::kPalmNormal_H, palm_normal_dir, q.tail<2>());
  if (r.wrist.valid) q_cmd.tail<2>() = r.wrist.clamped;
  // the squeezing spring as a bias error, Δθ = σ Jᵀ f (§10.2.1)
  r.bias = forceBias(model, q, palm_H_[s], force, p_.sigma);
  ArmVec angle = q_cmd + r.bias;
  for (Eigen::Index i = 0; i < 6; ++i) angle[i] = std::clamp(angle[i], model.lowerLimits()[i], model.upperLimits()[i]);
  r.command = makeArmCommand(angle, p_.stiffness, ArmVec::Zero());
  return r;
}

BimanualServo::Result BimanualServo::step(const ArmVec& q_r, const ArmVec& q_l, double heading, double dt) noexcept {
  BimanualInput in;
  in.heading = heading;
  in.height = p_.height;
  return step(q_r, q_l, in, dt);
}

BimanualServo::Result BimanualServo::step(const ArmVec& q_r, const ArmVec& q_l, const BimanualInput& in,
                                          double dt) noexcept {
  Result out;
  if (!q_r.allFinite() || !q_l.allFinite() || !std::isfinite(in.heading) || !std::isfinite(in.height) ||
      !std::isfinite(in.width) || in.width < 0.0 || !std::isfinite(dt) || dt < 0.0)
    return out;
  const Vec3 x_r = ik_[0]->arm().handPose(q_r) * palm_H_[0];
  const Vec3 x_l = ik_[1]->arm().handPose(q_l) * palm_H_[1];
  // d = ‖x_r − x_l‖ (§10.2.1), or the width asked for
  const double d = std::clamp(in.width > 0.0 ? in.width : (x_r - x_l).norm(), p_.min_width, p_.max_width);
  const double theta = std::clamp(in.heading, -p_.max_heading, p_.max_heading);
  out.targets = bimanualTargets(theta, p_.radius, in.height, d);
  out.servo_targets = out.targets;
  const Vec3 x_b = 0.5 * (x_r + x_l);
  const Vec3 e = out.targets.box - x_b;
  if (p_.max_box_error > 0.0 && e.norm() > p_.max_box_error) {
    // ours: the targets moved back toward the box, at most max_box_error from it
    const Vec3 shift = (p_.max_box_error / e.norm() - 1.0) * e;
    out.servo_targets.box += shift;
    out.servo_targets.right_palm += shift;
    out.servo_targets.left_palm += shift;
  }
  const BimanualTargets& st = out.servo_targets;
  if (in.squeeze) out.forces = squeezeForces(x_r, x_l, st.box, p_.squeeze_gain);  // f = −k_f (x − x_d)
  out.wrench = boxWrench(x_r, x_l, out.forces.right, out.forces.left);
  const Vec3 across = st.left_palm - st.right_palm;  // the palms face each other along it
  out.right = arm(0, q_r, st.right_palm, across, out.forces.right, dt);
  out.left = arm(1, q_l, st.left_palm, -across, out.forces.left, dt);
  out.status = Status::ok;
  return out;
}

}  // namespace domo::control
