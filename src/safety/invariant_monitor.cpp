#include "domo/safety/invariant_monitor.hpp"

#include <cmath>
#include <cstdio>

namespace domo::safety {

namespace {
constexpr double kStill = 1e-12;  // rad: a reference change below this is no motion
bool finite(double v) noexcept { return std::isfinite(v); }
}  // namespace

const char* toString(Invariant i) noexcept {
  switch (i) {
    case Invariant::finite_command: return "finite_command";
    case Invariant::command_limits: return "command_limits";
    case Invariant::torque_bound: return "torque_bound";
    case Invariant::watchdog_zero_force: return "watchdog_zero_force";
    case Invariant::hand_speed: return "hand_speed";
  }
  return "?";
}

InvariantMonitor::InvariantMonitor(const actuation::JointControllerParams& controller,
                                   const InvariantMonitorParams& params)
    : params_(params), dt_(1.0 / controller.rate_hz) {
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    min_angle_[j] = controller.joints[j].min_angle;
    max_angle_[j] = controller.joints[j].max_angle;
    max_torque_[j] = controller.joints[j].max_torque;
  }
}

void InvariantMonitor::violate(Invariant kind, std::int64_t tick, double now, int joint, double value,
                               double limit) noexcept {
  if (total_ == 0) first_ = InvariantViolation{kind, tick, now, joint, value, limit};
  ++total_;
  ++counts_[static_cast<std::size_t>(kind)];
}

void InvariantMonitor::checkTick(std::int64_t tick, double now, bool commanded, double last_command,
                                 const actuation::JointArray<actuation::JointCommand>& commands,
                                 const actuation::JointArray<actuation::JointOutput>& out) noexcept {
  using actuation::JointMode;
  ++ticks_;
  const bool timed_out =
      params_.check_watchdog && (!commanded || now - last_command > params_.command_timeout + params_.watchdog_grace);
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    const actuation::JointCommand& c = commands[j];
    const actuation::JointOutput& o = out[j];
    const int ji = static_cast<int>(j);
    const bool known_mode = c.mode == JointMode::angle || c.mode == JointMode::zero_force;
    // No NaN or infinite value reaches a motor command (§5.1: the DSP's input and output).
    if (!known_mode || !finite(c.angle) || !finite(c.stiffness) || !finite(c.bias_torque)) {
      violate(Invariant::finite_command, tick, now, ji, !finite(c.angle) ? c.angle : c.bias_torque, 0.0);
    } else if (!finite(o.desired_torque) || !finite(o.motor_command)) {
      violate(Invariant::finite_command, tick, now, ji, !finite(o.desired_torque) ? o.desired_torque : o.motor_command,
              0.0);
    }
    const bool angle_mode = known_mode && c.mode == JointMode::angle;
    if (angle_mode && (c.stiffness < 0.0 || c.stiffness > 1.0)) {
      violate(Invariant::command_limits, tick, now, ji, c.stiffness, 1.0);
    }
    // The reference driven out of the joint's limits (a reference that starts from a measured angle past
    // a soft limit and moves back toward the range is not).
    // At Kps = 0 the reference follows the measured joint (zero-gravity mode) and commands no motion.
    if (angle_mode && last_angle_mode_[j] && c.stiffness > 0.0 && finite(o.reference) &&
        ((o.reference > max_angle_[j] && o.reference > last_ref_[j] + kStill) ||
         (o.reference < min_angle_[j] && o.reference < last_ref_[j] - kStill))) {
      violate(Invariant::command_limits, tick, now, ji, o.reference,
              o.reference < min_angle_[j] ? min_angle_[j] : max_angle_[j]);
    }
    // Eq. 4.4: |τ_desired| ≤ B.
    if (finite(o.desired_torque) && std::abs(o.desired_torque) > max_torque_[j] + 1e-9) {
      violate(Invariant::torque_bound, tick, now, ji, o.desired_torque, max_torque_[j]);
    }
    // §5.1: on a command timeout the watched joints are limp.
    if (timed_out && params_.zero_force_on_timeout[j] && c.mode != JointMode::zero_force) {
      violate(Invariant::watchdog_zero_force, tick, now, ji, commanded ? now - last_command : -1.0,
              params_.command_timeout);
    }
    // θ̇_ref over the last tick, only where the reference was driven on both ticks: it restarts from the
    // measured angle when angle mode begins, and follows the measured joint at Kps = 0 (a jump onto the
    // joint when Kps drops to 0 is no commanded motion).
    const bool driven = angle_mode && c.stiffness > 0.0;
    ref_speed_[j] = driven && last_angle_mode_[j] && finite(o.reference) ? (o.reference - last_ref_[j]) / dt_ : 0.0;
    last_ref_[j] = o.reference;
    last_angle_mode_[j] = driven;
  }
}

void InvariantMonitor::checkHandSpeed(std::int64_t tick, double now, body::Side side,
                                      const ArmJacobian& jacobian) noexcept {
  if (!params_.check_hand_speed) return;
  const std::size_t begin = body::armBegin(side);
  Eigen::Matrix<double, static_cast<int>(body::kArmDof), 1> qd;
  for (std::size_t i = 0; i < body::kArmDof; ++i) qd[static_cast<Eigen::Index>(i)] = ref_speed_[begin + i];
  const double speed = (jacobian * qd).norm();  // §4.6.1: the commanded hand speed
  const double limit = params_.hand_speed_limit * (1.0 + params_.hand_speed_tolerance);
  if (finite(speed) && speed > limit) {
    violate(Invariant::hand_speed, tick, now, static_cast<int>(begin), speed, params_.hand_speed_limit);
  }
}

const char* InvariantMonitor::describe(char* buf, std::size_t size) const noexcept {
  if (size == 0) return buf;
  if (ok()) {
    std::snprintf(buf, size, "no violation");
    return buf;
  }
  std::snprintf(buf, size, "%s at tick %lld (%.3f s), joint %d: %.6g (limit %.6g); %llu violation(s) in all",
                toString(first_.kind), static_cast<long long>(first_.tick), first_.time, first_.joint, first_.value,
                first_.limit, static_cast<unsigned long long>(total_));
  return buf;
}

}  // namespace domo::safety
