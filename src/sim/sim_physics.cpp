#include "sim_physics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace domo::sim::detail {

using actuation::JointArray;
using actuation::JointCommand;

namespace {

body::RobotModel checkedModel(const body::RobotModel& m) {
  if (m.actuatedCount() != body::kJointCount) {
    throw std::invalid_argument("domo::sim::SimRobot: the robot model must have Domo's 29 actuated joints");
  }
  return m;
}

actuation::JointControllerParams makeControllerParams(const SimParams& p) {
  actuation::JointControllerParams c = actuation::domoJointControllerParams();
  c.rate_hz = p.physics_rate_hz;
  return c;
}

safety::InvariantMonitorParams invariantParams(const SimParams& p, const safety::SafetyMonitorParams& s) {
  safety::InvariantMonitorParams i;
  i.hand_speed_limit = s.hand_speed_limit;
  i.command_timeout = s.command_timeout;
  i.zero_force_on_timeout = s.zero_force_on_timeout;
  i.check_hand_speed = p.run_safety_monitor && p.hic_speed_limit;
  i.check_watchdog = p.run_safety_monitor;
  return i;
}

void validateParams(const SimParams& p) {
  auto bad = [](const char* field, const char* why) {
    throw std::invalid_argument(std::string("SimParams: ") + field + ": " + why);
  };
  if (!(p.physics_rate_hz >= 100.0 && p.physics_rate_hz <= 10000.0)) {
    bad("physics_rate_hz", "must be in [100, 10000]");
  }
  if (!(p.camera_rate_hz > 0.0 && p.camera_rate_hz <= p.physics_rate_hz)) {
    bad("camera_rate_hz", "must be in (0, physics_rate_hz]");
  }
  if (p.image_width <= 0 || p.image_height <= 0) bad("image_width/height", "must be > 0");
  if (p.image_width * p.eye_intrinsics.height != p.image_height * p.eye_intrinsics.width) {
    bad("image_width/height", "must have the aspect ratio of eye_intrinsics");
  }
  if (p.external_width <= 0 || p.external_height <= 0) bad("external_width/height", "must be > 0");
  if (!(p.image_noise_stddev >= 0.0)) bad("image_noise_stddev", "must be >= 0");
}

}  // namespace

Physics::Physics(const body::RobotModel& m, const Scenario& s, const SimParams& p)
    : params_(p),
      model_(checkedModel(m)),
      data_(model_),
      q29_(VecX::Zero(static_cast<Eigen::Index>(body::kJointCount))),
      world_(model_, s, p),
      ctrl_params_(makeControllerParams(p)),
      controller_(ctrl_params_),
      safety_(safety::SafetyMonitorParams{}),
      invariants_(ctrl_params_, invariantParams(p, safety_.params())),
      sea_(ctrl_params_, p.drive) {
  validateParams(p);
  dt_ = 1.0 / p.physics_rate_hz;
  dt_ns_ = static_cast<std::int64_t>(std::llround(1e9 / p.physics_rate_hz));
  mjModel* mm = world_.m();
  for (const body::JointInfo& J : model_.joints()) {
    if (!J.isMimic()) continue;
    const int jid = mj_name2id(mm, mjOBJ_JOINT, J.name.c_str());
    if (jid < 0) continue;
    mimics_.push_back(MimicJoint{mm->jnt_qposadr[jid], static_cast<std::size_t>(J.master), J.multiplier, J.offset});
  }
  head_body_ = world_.bodyOrMinus1("head_link");
  arm_jacobian_.setZero(6, static_cast<Eigen::Index>(body::kArmDof));
  arm_chain_[0] = &model_.armChain(body::Side::right);
  arm_chain_[1] = &model_.armChain(body::Side::left);
  for (int side = 0; side < 2; ++side) {
    nominal_arm_speed_[static_cast<std::size_t>(side)] =
        safety::SafetyMonitor::nominalArmSpeeds(static_cast<body::Side>(side), ctrl_params_);
  }

  // Initial posture.
  JointArray<double> q0{};
  for (const auto& [name, angle] : s.robot.initial_posture) {
    const auto j = body::jointFromName(name);
    if (j) q0[body::index(*j)] = angle;
  }
  setPosture(q0);
}

void Physics::setPosture(const JointArray<double>& q) {
  mjModel* m = world_.m();
  mjData* d = world_.d();
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    d->qpos[world_.jointQpos()[j]] = q[j];
    d->qvel[world_.jointDof()[j]] = 0.0;
  }
  for (const MimicJoint& mj : mimics_) d->qpos[mj.qpos] = mj.multiplier * q[mj.master] + mj.offset;
  mj_forward(m, d);
  computeGravity(false);  // the true posture: the springs are placed to hold it
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    // The spring holds the joint against gravity: k (θm − θ) = G(Θ), the holding torque.
    sea_.place(j, q[j], gravity_[j]);
    commands_[j] = JointCommand{q[j], 0.0, 0.0, actuation::JointMode::zero_force};
  }
  controller_.reset();
  measure();
  rendered_meas_ = meas_;
}

void Physics::measure() noexcept {
  const mjData* d = world_.d();
  const CalibrationDraw& cal = world_.calibration();
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    const double q = d->qpos[world_.jointQpos()[j]];
    meas_[j].angle = q + cal.joint_offset[j];  // the encoder's calibration offset (zero unless modelled)
    meas_[j].velocity = d->qvel[world_.jointDof()[j]];
    meas_[j].spring_torque = sea_.springTorque(j, q);
  }
}

void Physics::refresh() noexcept {
  mj_forward(world_.m(), world_.d());
  measure();
  rendered_meas_ = meas_;
}

void Physics::computeGravity(bool measured) noexcept {
  const mjData* d = world_.d();
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    q29_[static_cast<Eigen::Index>(j)] = measured ? meas_[j].angle : d->qpos[world_.jointQpos()[j]];
  }
  body::forwardKinematics(model_, data_, q29_);
  const VecX& hold = body::computeGravityTorques(model_, data_);  // ∂U/∂Θ, the holding torque
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    // actuation takes the holding torque G (gravity_compensation.hpp)
    gravity_[j] = hold[static_cast<Eigen::Index>(j)];
  }
}

void Physics::step(double t) noexcept {
  mjModel* m = world_.m();
  mjData* d = world_.d();
  // DSP layer (§5.1): safety monitor, then the joint controller (Eq. 4.4 with the force loop of Eq. 4.2), on G(Θ).
  computeGravity(true);  // forward kinematics of this tick's measured posture, then G(Θ)
  if (params_.run_safety_monitor && params_.hic_speed_limit && steps_ % 10 == 0) updateSpeedLimits();
  if (params_.run_safety_monitor) {
    watchdog_expired_ = safety_.filter(t, commands_, filtered_);
  } else {
    filtered_ = commands_;
    watchdog_expired_ = false;
  }
  controller_.step(filtered_, meas_, gravity_, out_);
  if (params_.check_invariants) checkInvariants(t);
  // Physical layer: spring torques on the SEA joints, motor torques on the stiff joints.
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    const int dof = world_.jointDof()[j];
    if (sea_.joint(j).is_sea) {
      const double tau_s = meas_[j].spring_torque;
      d->qfrc_applied[dof] = tau_s;
      sea_.integrate(j, out_[j].motor_command, tau_s, dt_);
    } else {
      d->qfrc_applied[dof] = out_[j].motor_command;
    }
  }
  mj_step(m, d);
  if (d->warning[mjWARN_BADQACC].number != bad_qacc_seen_) {
    // MuJoCo reset the state; relax the motors onto the reset posture so the springs do not snap.
    bad_qacc_seen_ = d->warning[mjWARN_BADQACC].number;
    ++instabilities_;
    for (std::size_t j = 0; j < body::kJointCount; ++j) sea_.place(j, d->qpos[world_.jointQpos()[j]], 0.0);
    controller_.reset();
  }
  ++steps_;
  rendered_meas_ = meas_;  // the state mj_step left its link and camera poses at
  measure();               // what the DSPs will sample at the next tick (and what jointState() reports)
}

/// §4.6.1: joint speed limits that keep each hand below the HIC-derived hand speed (0.84 m/s),
/// from the arm's position Jacobian at the current posture; 100 Hz, written into the DSP controller.
/// Needs the forward kinematics of computeGravity() (this tick's posture).
void Physics::updateSpeedLimits() noexcept {
  for (int side = 0; side < 2; ++side) {
    const body::Side s = static_cast<body::Side>(side);
    const std::size_t k = static_cast<std::size_t>(side);
    body::chainJacobian(model_, data_, *arm_chain_[k], arm_jacobian_);
    const safety::ArmJacobian Jp = arm_jacobian_.topRows<3>();
    arm_jp_[k] = Jp;
    const safety::ArmVector limits = safety_.armSpeedLimits(Jp, nominal_arm_speed_[k]);
    safety::SafetyMonitor::applyArmSpeedLimits(s, limits, controller_);
  }
}

/// The safety invariants of this tick (docs/reliability.md "Invariants"); new violations go to the
/// process-wide tally (sim/invariants.hpp).
void Physics::checkInvariants(double t) noexcept {
  const safety::CommandWatchdog& w = safety_.watchdog();
  invariants_.checkTick(steps_, t, w.everFed(), w.lastCommandTime(), filtered_, out_);
  if (params_.hic_speed_limit && steps_ % 10 == 0) {  // with the Jacobian updateSpeedLimits() took this tick
    invariants_.checkHandSpeed(steps_, t, body::Side::right, arm_jp_[0]);
    invariants_.checkHandSpeed(steps_, t, body::Side::left, arm_jp_[1]);
  }
  if (invariants_.total() != invariants_reported_) {
    reportInvariantViolations(invariants_, invariants_.total() - invariants_reported_);
    invariants_reported_ = invariants_.total();
  }
}

void Physics::command(const robot::RobotCommand& cmd) noexcept {
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    if ((cmd.mask >> j) & 1u) commands_[j] = cmd.joints[j];
  }
  safety_.commandReceived(time());
}

Vec3 Physics::headGyro() const noexcept {
  if (head_body_ < 0) return Vec3::Zero();
  mjtNum v[6];
  mj_objectVelocity(world_.m(), world_.d(), mjOBJ_BODY, head_body_, v, 1);
  return Vec3(v[0], v[1], v[2]);
}

}  // namespace domo::sim::detail
