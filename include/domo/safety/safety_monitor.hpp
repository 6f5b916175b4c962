#pragma once
// The safety monitor (thesis §4.6.1 and §5.1): joint speed limits derived from an HIC target, and a
// command watchdog that puts the arms in zero-force mode (Kps = 0, gravity compensated: limp but
// not falling) when commands stop arriving, and restores control when they resume.
//
// Place in the layering (docs/safety.md): filter() runs every DSP tick just before
// actuation::JointController::step(); armSpeedLimits() runs at 100 Hz in the sensorimotor layer with
// the arm Jacobian and its result is written to the controller with applyArmSpeedLimits().
#include "domo/actuation/joint_controller.hpp"
#include "domo/body/joints.hpp"
#include "domo/safety/command_watchdog.hpp"
#include "domo/safety/hic.hpp"
#include "domo/safety/speed_limit.hpp"

namespace domo::safety {

/// The 12 arm joints: the joints the watchdog puts in zero-force mode by default (§5.1: "the arms
/// will switch into a zero-force mode"). Hands and head keep their last command.
actuation::JointArray<bool> armJointMask() noexcept;

struct SafetyMonitorParams {
  double hand_speed_limit = 0.84;  // [m/s] DSP-limited hand speed that keeps Domo's HIC near 100 (§4.6.1)
  // [s] no command for longer than this → zero-force mode (ours: 10 missed 100 Hz cycles)
  double command_timeout = 0.1;
  actuation::JointArray<bool> zero_force_on_timeout = armJointMask();  // joints made limp on timeout

  /// The same parameters with the hand speed limit computed from an HIC target with the HIC model
  /// (for Domo's Fig. 4-13 parameters and HIC 100 this gives 0.80 m/s, not the thesis's 0.84).
  static SafetyMonitorParams fromHicTarget(const HicParams& hic, double target_hic);
};

class SafetyMonitor {
 public:
  /// Throws std::invalid_argument for a non-finite or non-positive speed limit or timeout.
  explicit SafetyMonitor(const SafetyMonitorParams& params = SafetyMonitorParams{});

  /// A command from the sensorimotor layer arrived at time now [s].
  void commandReceived(double now) noexcept { watchdog_.feed(now); }

  /// Per DSP tick: out = in, except that while the watchdog is expired the watched joints get a
  /// zero-force command. Returns true while expired. No allocation.
  bool filter(double now, const actuation::JointArray<actuation::JointCommand>& in,
              actuation::JointArray<actuation::JointCommand>& out) noexcept;

  /// Joint speed limits for one arm that keep the hand below hand_speed_limit (speed_limit.hpp),
  /// from the hand's 3×6 position Jacobian at the current pose, or from lever-arm bounds.
  ArmVector armSpeedLimits(const ArmJacobian& jacobian, const ArmVector& nominal) const noexcept {
    return jointSpeedLimits(jacobian, nominal, params_.hand_speed_limit);
  }
  ArmVector armSpeedLimits(const ArmVector& lever_arms, const ArmVector& nominal) const noexcept {
    return jointSpeedLimits(lever_arms, nominal, params_.hand_speed_limit);
  }
  /// The nominal limits of one arm taken from the controller's parameters.
  static ArmVector nominalArmSpeeds(body::Side side, const actuation::JointControllerParams& params) noexcept;
  /// Writes one arm's limits to the controller; false if any limit was rejected (non-finite, ≤ 0).
  static bool applyArmSpeedLimits(body::Side side, const ArmVector& limits,
                                  actuation::JointController& controller) noexcept;

  /// True when the measured hand speed ‖J Θ̇‖ exceeds the limit.
  bool handSpeedExceeded(
      const ArmJacobian& jacobian,
      const Eigen::Matrix<double, static_cast<int>(body::kArmDof), 1>& joint_velocity) const noexcept {
    return handSpeed(jacobian, joint_velocity) > params_.hand_speed_limit;
  }

  const SafetyMonitorParams& params() const noexcept { return params_; }
  const CommandWatchdog& watchdog() const noexcept { return watchdog_; }
  double handSpeedLimit() const noexcept { return params_.hand_speed_limit; }

 private:
  SafetyMonitorParams params_;
  CommandWatchdog watchdog_;
};

}  // namespace domo::safety
