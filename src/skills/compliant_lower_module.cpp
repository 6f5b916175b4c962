// CompliantLower on one arm as a Slate module (compliant_lower_module.hpp).
#include "domo/skills/compliant_lower_module.hpp"

#include <algorithm>
#include <stdexcept>

#include "domo/control/arm_command.hpp"
#include "domo/skills/arm_modules.hpp"
#include "domo/skills/surface_test.hpp"  // withinLimits

namespace domo::skills {

void CompliantLowerModuleParams::validate() const {
  if (!(speed > 0.0)) throw std::invalid_argument("CompliantLowerModuleParams.speed: must be > 0");
  if (!(arm_stiffness >= 0.0 && arm_stiffness <= 1.0) || !(wrist_stiffness >= 0.0 && wrist_stiffness <= 1.0))
    throw std::invalid_argument("CompliantLowerModuleParams.arm_stiffness/wrist_stiffness: must be in [0, 1]");
  if (period_ms <= 0) throw std::invalid_argument("CompliantLowerModuleParams.period_ms: must be > 0");
}

CompliantLowerModule::CompliantLowerModule(slate::Process& p, const BodyModules& body, body::Side side,
                                           const CompliantLowerModuleParams& params)
    : MotorModule(p, "CompliantLower", body.bridge, side),
      params_(params),
      kit_(body.kit.arm(side)),
      lower_(body.kit.arm(side).arm(), params.lower) {
  params_.validate();
  arm_ = bridge_.claimArm(*this, side, params_.fixed_priority);
  stiffness_ = control::ArmStiffnessRequest(*this, body.stiffness_wires, side, params_.stiffness_priority);
  lower_wire_ = &p.wire<CompliantLowerStatus>(name() + ".Lower");
  lower_out_ = writes(*lower_wire_);
  point_wire_ = &p.wire<Stamped<Vec3>>(name() + ".Point");
  point_ = reads(*point_wire_);
  addThread("lower", params_.period_ms, [this] { update(); });
}

void CompliantLowerModule::update() noexcept {
  const double t = now();
  const bool owns_arm = owns(bridge_.arbitrator(robot::arm(side_)));
  const bool taken = takes(owns_arm);
  const body::ArmModel& arm = kit_.arm();
  const ArmVec q = measuredArm(bridge_, side_).cwiseMax(arm.lowerLimits()).cwiseMin(arm.upperLimits());
  if (!owns_arm) {
    // Writing is the request for the arm (only the owner's command is forwarded): hold where it is.
    arm_.write(withinLimits(control::makeArmCommand(q, params_.arm_stiffness, ArmVec::Zero()), arm));
    stiffness_.release();
    lower_.reset();
    ls_ = CompliantLowerStatus{};
    setPhase(MotorPhase::idle, t);
    lower_out_.write(ls_);
    publish();
    return;
  }
  if (taken || lower_.phase() == control::CompliantLower::Phase::idle) {
    lower_.start(q);
    start_q_ = q;
    start_x_ = arm.handPose(q).translation();
    last_z_ = start_x_.z();
    start_phi_ = kit_.ik().swivelAngle(q);
    const Stamped<Vec3>& point = *point_;
    lower_point_ = point.ok() && point.value.allFinite();
    point_H_ = lower_point_ ? point.value : Vec3::Zero();
    start_point_ = arm.handPose(q) * point_H_;
    ls_.since = t;
  }
  stiffness_.request(params_.arm_stiffness, params_.wrist_stiffness);
  // Kps = 0, τ_bias = Jᵀ[0, 0, −f_z, 0, 0, 0]ᵀ (§7.4)
  const control::CompliantLower::Result r = lower_.step(q);
  if (!r.ok()) {
    setPhase(MotorPhase::failed, t);
    publish();
    return;  // no command from a non-finite posture: the bridge keeps the last one
  }
  // Ours (as SurfacePlace): the arm follows a target descending at `speed`, at low stiffness, with the bias.
  const double drop = std::min(params_.speed * (t - ls_.since), params_.lower.max_descent);
  const Vec3 x = start_x_ - Vec3(0.0, 0.0, drop);
  ArmVec goal = start_q_;
  const kinematics::CanonicalMatch match = kit_.postures().nearest(x);
  if (lower_point_) {
    // The point straight down: the wrist centre moved (start wrist and swivel angles) until it lands.
    const Vec3 p_goal = start_point_ - Vec3(0.0, 0.0, drop);
    Vec3 w = x;
    for (int k = 0; k < 3; ++k) {
      const kinematics::IkSolution sol = kit_.ik().solveWithinLimits(w, start_phi_, start_q_.tail<2>(), start_q_);
      if (!sol.reachable() || !sol.withinLimits()) break;
      goal = sol.q;
      w += p_goal - arm.handPose(sol.q) * point_H_;
    }
  } else if (match.ok()) {
    const kinematics::IkSolution sol = kit_.ik().solveWithinLimits(x, match.phi, start_q_.tail<2>(), start_q_);
    if (sol.reachable() && sol.withinLimits()) goal = sol.q;
  }
  robot::ArmCommand cmd = r.command;
  for (std::size_t i = 0; i < body::kArmDof; ++i) {
    cmd.joints[i].mode = robot::JointMode::angle;
    cmd.joints[i].angle = goal[static_cast<Eigen::Index>(i)];
    cmd.joints[i].stiffness = i < 4 ? params_.arm_stiffness : params_.wrist_stiffness;
  }
  arm_.write(withinLimits(cmd, arm));
  ls_.phase = r.phase;
  ls_.descent = r.descent;
  ls_.hand_W = r.hand;
  ls_.hand_speed_z = (r.hand.z() - last_z_) / (params_.period_ms * 1e-3);
  last_z_ = r.hand.z();
  lower_out_.write(ls_);
  setPhase(r.phase == control::CompliantLower::Phase::no_surface ? MotorPhase::failed : MotorPhase::moving, t);
  publish();
}

}  // namespace domo::skills
