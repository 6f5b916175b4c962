#include "domo/safety/safety_monitor.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace domo::safety {

actuation::JointArray<bool> armJointMask() noexcept {
  actuation::JointArray<bool> m{};
  for (std::size_t i = 0; i < body::kJointCount; ++i) m[i] = body::isArm(static_cast<body::Joint>(i));
  return m;
}

SafetyMonitorParams SafetyMonitorParams::fromHicTarget(const HicParams& hic, double target_hic) {
  const double v = speedForHic(hic, target_hic);
  if (!std::isfinite(v) || v <= 0.0) {
    std::ostringstream os;
    os << "SafetyMonitorParams::fromHicTarget: target HIC " << target_hic << " gives no positive hand speed (" << v
       << ")";
    throw std::invalid_argument(os.str());
  }
  SafetyMonitorParams p;
  p.hand_speed_limit = v;
  return p;
}

SafetyMonitor::SafetyMonitor(const SafetyMonitorParams& params) : params_(params), watchdog_(params.command_timeout) {
  auto check = [](const char* field, double v) {
    if (!std::isfinite(v) || v <= 0.0) {
      std::ostringstream os;
      os << "SafetyMonitorParams: " << field << " = " << v << ": must be finite and > 0";
      throw std::invalid_argument(os.str());
    }
  };
  check("hand_speed_limit", params.hand_speed_limit);
  check("command_timeout", params.command_timeout);
}

bool SafetyMonitor::filter(double now, const actuation::JointArray<actuation::JointCommand>& in,
                           actuation::JointArray<actuation::JointCommand>& out) noexcept {
  const bool expired = watchdog_.update(now);
  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    out[i] = in[i];
    if (expired && params_.zero_force_on_timeout[i]) {
      // §5.1: lost commands → zero-force mode (gravity compensated by the joint controller).
      out[i].mode = actuation::JointMode::zero_force;
      out[i].stiffness = 0.0;
      out[i].bias_torque = 0.0;
    }
  }
  return expired;
}

ArmVector SafetyMonitor::nominalArmSpeeds(body::Side side, const actuation::JointControllerParams& params) noexcept {
  ArmVector v{};
  const std::size_t b = body::armBegin(side);
  for (std::size_t i = 0; i < body::kArmDof; ++i) v[i] = params.joints[b + i].max_speed;
  return v;
}

bool SafetyMonitor::applyArmSpeedLimits(body::Side side, const ArmVector& limits,
                                        actuation::JointController& controller) noexcept {
  bool ok = true;
  const std::size_t b = body::armBegin(side);
  for (std::size_t i = 0; i < body::kArmDof; ++i) ok = controller.setSpeedLimit(b + i, limits[i]) && ok;
  return ok;
}

}  // namespace domo::safety
