#include "domo/actuation/joint_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace domo::actuation {
namespace {

using body::Joint;

// Joint groups of Domo (docs/actuation.md has the table and the reasons for each value).
enum class Group { shoulder, upper_arm, wrist, finger, neck_sea, neck_pan, head_differential, eye, eyelids };

Group groupOf(Joint j) {
  switch (j) {
    case Joint::right_shoulder_pitch:
    case Joint::right_shoulder_roll:
    case Joint::left_shoulder_pitch:
    case Joint::left_shoulder_roll: return Group::shoulder;
    case Joint::right_shoulder_yaw:
    case Joint::right_elbow_pitch:
    case Joint::left_shoulder_yaw:
    case Joint::left_elbow_pitch: return Group::upper_arm;
    case Joint::right_wrist_roll:
    case Joint::right_wrist_pitch:
    case Joint::left_wrist_roll:
    case Joint::left_wrist_pitch: return Group::wrist;
    case Joint::neck_pitch:
    case Joint::neck_roll: return Group::neck_sea;
    case Joint::neck_pan: return Group::neck_pan;
    case Joint::head_roll:
    case Joint::head_pitch: return Group::head_differential;
    case Joint::eye_tilt:
    case Joint::right_eye_pan:
    case Joint::left_eye_pan: return Group::eye;
    case Joint::eyelids: return Group::eyelids;
    default: return Group::finger;  // the 8 hand joints
  }
}

// The arm SEA of §4.2.1: Ks = 91 kN/m, ballscrew pitch 1.5 mm, stall force ≈ 800 N; the rotor
// inertia is chosen so that N² I_motor = 12 kg, the Mrotor of Fig. 4-13 (ours).
SeaParams armSea(double lever_arm) {
  SeaParams s;
  s.spring_stiffness = 91.0e3;
  s.gear_ratio = 2.0 * M_PI / 1.5e-3;
  s.motor_inertia = 12.0 / (s.gear_ratio * s.gear_ratio);
  s.motor_damping = 0.0;
  s.lever_arm = lever_arm;
  s.max_force = 800.0;
  return s;
}

ForceGains armForceGains() {
  ForceGains g;
  g.kfp = 3.0;
  g.kfd = 0.032;  // ζ ≈ 0.7 of the fixed-load force loop: 1.4 sqrt(Ks (1 + Kfp) N² I) / Ks
  g.kff = 1.0;
  g.derivative_cutoff_hz = 200.0;
  return g;
}

// The hand SEA of §4.2.1: Ks = 21 kN/m; 13 mm brushed motor with a 67:1 gearhead on a 6 mm lever
// (ours), N² I_motor ≈ 5.4 kg; 75 N at the spring = 0.45 N m at the knuckle, about the 5.4 N
// fingertip force of §4.2.1 at 80 mm.
SeaParams handSea() {
  SeaParams s;
  s.spring_stiffness = 21.0e3;
  s.lever_arm = 0.006;
  s.gear_ratio = 67.0 / s.lever_arm;
  s.motor_inertia = 4.3e-8;
  s.motor_damping = 0.0;
  s.max_force = 75.0;
  return s;
}

ForceGains handForceGains() {
  ForceGains g;
  g.kfp = 3.0;
  g.kfd = 0.045;  // ζ ≈ 0.7 with Ks = 21 kN/m and N² I ≈ 5.4 kg
  g.kff = 1.0;
  g.derivative_cutoff_hz = 200.0;
  return g;
}

AngleGains gains(double kpp, double kbp, double kpi, double kbi, double kpd) {
  AngleGains g;
  g.kpp = kpp;
  g.kbp = kbp;
  g.kpi = kpi;
  g.kbi = kbi;
  g.kpd = kpd;
  return g;
}

void fail(std::string_view joint, std::string_view field, std::string_view problem, double value) {
  std::ostringstream os;
  os << "JointControllerParams: joint '" << joint << "', " << field << " = " << value << ": " << problem;
  throw std::invalid_argument(os.str());
}

void requirePositive(std::string_view joint, std::string_view field, double v) {
  if (!std::isfinite(v) || v <= 0.0) fail(joint, field, "must be finite and > 0", v);
}
void requireNonNegative(std::string_view joint, std::string_view field, double v) {
  if (!std::isfinite(v) || v < 0.0) fail(joint, field, "must be finite and >= 0", v);
}

bool finite(double v) noexcept { return std::isfinite(v); }

}  // namespace

JointParams domoJointParams(Joint joint) {
  JointParams p;
  switch (groupOf(joint)) {
    case Group::shoulder:  // differential shoulder pitch/roll, actuators in the torso (§4.3.1)
      p.is_sea = true;
      p.sea = armSea(0.04);
      p.force = armForceGains();
      p.angle = gains(30.0, 0.5, 15.0, 0.3, 3.5);
      p.max_speed = 1.0;
      p.max_torque = 32.0;
      p.min_angle = -2.6;
      p.max_angle = 2.6;
      break;
    case Group::upper_arm:  // shoulder yaw and elbow pitch, actuators in the bicep
      p.is_sea = true;
      p.sea = armSea(0.03);
      p.force = armForceGains();
      p.angle = gains(20.0, 0.5, 10.0, 0.2, 1.8);
      p.max_speed = 1.5;
      p.max_torque = 24.0;
      p.min_angle = -2.6;
      p.max_angle = 2.6;
      break;
    case Group::wrist:  // wrist roll and pitch, cables through the elbow
      p.is_sea = true;
      p.sea = armSea(0.012);
      p.force = armForceGains();
      p.angle = gains(4.0, 0.5, 2.0, 0.2, 0.15);
      p.max_speed = 3.0;
      p.max_torque = 9.6;
      p.min_angle = -2.6;
      p.max_angle = 2.6;
      break;
    case Group::finger:  // three top-knuckle SEAs and the spread (§4.4.1)
      p.is_sea = true;
      p.sea = handSea();
      p.force = handForceGains();
      p.angle = gains(0.3, 0.5, 0.2, 0.3, 0.01);
      p.max_speed = 4.0;
      p.max_torque = 0.45;
      p.min_angle = -1.8;
      p.max_angle = 1.8;
      break;
    case Group::neck_sea:  // SEA universal joint of the neck (§4.5.1); Ks of the arm SEA (ours)
      p.is_sea = true;
      p.sea = armSea(0.03);
      p.force = armForceGains();
      p.angle = gains(15.0, 0.5, 8.0, 0.2, 1.0);
      p.max_speed = 2.0;
      p.max_torque = 24.0;
      p.min_angle = -1.5;
      p.max_angle = 1.5;
      break;
    case Group::neck_pan:
      p.is_sea = false;
      p.angle = gains(5.0, 0.5, 2.0, 0.2, 0.3);
      p.max_speed = 3.0;
      p.max_torque = 5.0;
      p.min_angle = -1.5;
      p.max_angle = 1.5;
      break;
    case Group::head_differential:  // upper-head roll and tilt (cable differential)
      p.is_sea = false;
      p.angle = gains(2.0, 0.5, 1.0, 0.2, 0.1);
      p.max_speed = 3.0;
      p.max_torque = 2.0;
      p.min_angle = -0.8;
      p.max_angle = 0.8;
      break;
    case Group::eye:  // eye tilt and pans: saccades up to 900 deg/s (§4.5.1)
      p.is_sea = false;
      p.angle = gains(0.05, 0.3, 0.02, 0.1, 0.0008);
      p.max_speed = 900.0 * M_PI / 180.0;
      p.max_torque = 0.05;
      p.min_angle = -0.8;
      p.max_angle = 0.8;
      break;
    case Group::eyelids:
      p.is_sea = false;
      p.angle = gains(0.05, 0.3, 0.02, 0.1, 0.001);
      p.max_speed = 10.0;
      p.max_torque = 0.05;
      p.min_angle = -1.0;
      p.max_angle = 1.0;
      break;
  }
  return p;
}

JointControllerParams domoJointControllerParams() {
  JointControllerParams p;
  p.rate_hz = 1000.0;
  for (std::size_t i = 0; i < body::kJointCount; ++i) p.joints[i] = domoJointParams(static_cast<Joint>(i));
  return p;
}

void validate(const JointControllerParams& params) {
  if (!std::isfinite(params.rate_hz) || params.rate_hz <= 0.0) {
    std::ostringstream os;
    os << "JointControllerParams: rate_hz = " << params.rate_hz << ": must be finite and > 0";
    throw std::invalid_argument(os.str());
  }
  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    const JointParams& p = params.joints[i];
    const std::string_view n = body::kJointNames[i];
    if (p.is_sea) {
      requirePositive(n, "sea.spring_stiffness", p.sea.spring_stiffness);
      requirePositive(n, "sea.motor_inertia", p.sea.motor_inertia);
      requirePositive(n, "sea.gear_ratio", p.sea.gear_ratio);
      requireNonNegative(n, "sea.motor_damping", p.sea.motor_damping);
      requirePositive(n, "sea.lever_arm", p.sea.lever_arm);
      requirePositive(n, "sea.max_force", p.sea.max_force);
      requireNonNegative(n, "force.kfp", p.force.kfp);
      requireNonNegative(n, "force.kfd", p.force.kfd);
      requireNonNegative(n, "force.kff", p.force.kff);
      requireNonNegative(n, "force.derivative_cutoff_hz", p.force.derivative_cutoff_hz);
    }
    requireNonNegative(n, "angle.kpp", p.angle.kpp);
    requirePositive(n, "angle.kbp", p.angle.kbp);
    requireNonNegative(n, "angle.kpi", p.angle.kpi);
    requireNonNegative(n, "angle.kbi", p.angle.kbi);
    requireNonNegative(n, "angle.kpd", p.angle.kpd);
    requirePositive(n, "max_speed", p.max_speed);
    requirePositive(n, "max_torque", p.max_torque);
    // Joint limits may be infinite (continuous joints) but not NaN or inverted.
    if (std::isnan(p.min_angle) || (std::isinf(p.min_angle) && p.min_angle > 0.0)) {
      fail(n, "min_angle", "must be a number below +inf", p.min_angle);
    }
    if (std::isnan(p.max_angle) || (std::isinf(p.max_angle) && p.max_angle < 0.0)) {
      fail(n, "max_angle", "must be a number above -inf", p.max_angle);
    }
    if (p.min_angle >= p.max_angle) fail(n, "min_angle", "must be < max_angle", p.min_angle);
  }
}

void applyModelLimits(JointControllerParams& params, const JointArray<double>& lower, const JointArray<double>& upper,
                      const JointArray<double>& velocity, const JointArray<double>& effort) {
  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    JointParams& p = params.joints[i];
    p.min_angle = lower[i];
    p.max_angle = upper[i];
    p.max_speed = velocity[i];
    if (effort[i] < p.max_torque) p.max_torque = effort[i];
  }
}

JointOutput stepJoint(const JointParams& p, const JointCommand& cmd, const JointMeasurement& state,
                      double gravity_torque, JointAngleController& angle, SeaForceLoop& force,
                      double& last_gravity) noexcept {
  JointOutput out;
  std::uint16_t bits = JointStatus::ok;

  // G(Θ): a non-finite value is replaced by the last finite one (gravity changes slowly).
  if (finite(gravity_torque)) {
    last_gravity = gravity_torque;
  } else {
    bits |= JointStatus::invalid_gravity;
  }
  const double g = last_gravity;

  const bool state_ok = finite(state.angle) && finite(state.velocity);
  const bool command_ok = finite(cmd.angle) && finite(cmd.stiffness) && finite(cmd.bias_torque) &&
                          cmd.stiffness >= 0.0 && cmd.stiffness <= 1.0 &&
                          (cmd.mode == JointMode::angle || cmd.mode == JointMode::zero_force);
  if (!command_ok) bits |= JointStatus::invalid_command;
  if (!state_ok) bits |= JointStatus::invalid_state;

  double tau;
  if (command_ok && state_ok && cmd.mode == JointMode::angle) {
    double target = cmd.angle;
    if (target < p.min_angle || target > p.max_angle) {
      target = std::clamp(target, p.min_angle, p.max_angle);
      bits |= JointStatus::angle_clamped;
    }
    // Eq. 4.4, thesis §4.3.2 (with the gravity compensation of §4.3.2: + G(Θ), the holding torque).
    tau = angle.step(target, cmd.stiffness, cmd.bias_torque, state.angle, state.velocity, g);
    if (angle.speedLimited()) bits |= JointStatus::speed_limited;
  } else {
    // Zero-force mode, or the safe state for a rejected command or state: gravity compensation only.
    tau = angle.zeroForce(state.angle, g, state_ok);
  }
  if (std::abs(tau) > p.max_torque) {
    tau = std::clamp(tau, -p.max_torque, p.max_torque);
    bits |= JointStatus::torque_saturated;
  }
  out.reference = angle.reference();

  double motor = tau;
  double motor_force = 0.0;
  if (p.is_sea) {
    if (finite(state.spring_torque)) {
      // Eq. 4.2, thesis §4.3.2: the force loop around the sensed spring force, in the SEA's units.
      const double r = p.sea.lever_arm;
      motor_force = force.step(tau / r, state.spring_torque / r);
      if (force.saturated()) bits |= JointStatus::force_saturated;
      motor = motor_force * r;
    } else {
      // Without the spring sensor the force loop cannot run: the motor is switched off (the
      // spring stays passive) and the loop restarts cleanly when the sensor returns.
      bits |= JointStatus::invalid_state;
      force.reset();
      motor = 0.0;
      motor_force = 0.0;
    }
  }
  if (!finite(tau) || !finite(motor) || !finite(motor_force)) {
    bits |= JointStatus::invalid_output;
    tau = 0.0;
    motor = 0.0;
    motor_force = 0.0;
    angle.reset();
    force.reset();
  }
  out.desired_torque = tau;
  out.motor_command = motor;
  out.motor_force = motor_force;
  out.status.bits = bits;
  return out;
}

JointController::JointController(const JointControllerParams& params) : params_(params), dt_(0.0) {
  validate(params_);
  dt_ = 1.0 / params_.rate_hz;
  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    const JointParams& p = params_.joints[i];
    angle_[i] = JointAngleController(p.angle, p.max_speed, dt_);
    force_[i] = SeaForceLoop(p.force, dt_, p.sea.max_force);
    last_gravity_[i] = 0.0;
  }
}

void JointController::step(const JointArray<JointCommand>& commands, const JointArray<JointMeasurement>& state,
                           const JointArray<double>& gravity_torque, JointArray<JointOutput>& out) noexcept {
  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    out[i] =
        stepJoint(params_.joints[i], commands[i], state[i], gravity_torque[i], angle_[i], force_[i], last_gravity_[i]);
  }
}

void JointController::reset() noexcept {
  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    angle_[i].reset();
    force_[i].reset();
    last_gravity_[i] = 0.0;
  }
}

bool JointController::setSpeedLimit(std::size_t joint, double max_speed) noexcept {
  if (joint >= body::kJointCount || !std::isfinite(max_speed) || max_speed <= 0.0) return false;
  angle_[joint].setMaxSpeed(max_speed);  // params_ keeps the configured (nominal) limit
  return true;
}

}  // namespace domo::actuation
