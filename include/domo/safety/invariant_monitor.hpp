#pragma once
// InvariantMonitor: the safety invariants checked on every DSP tick (1 kHz) of a run, so that a fault
// anywhere above the DSP layer shows as the tick, the joint and the value that broke one, not as a
// strange motion later (docs/reliability.md "Invariants"). Checked after the joint controller's step:
//
//   finite_command      the command the controller ran on (after the safety monitor's filter) and its
//                       outputs τ_desired and the motor command are finite, the mode is known;
//   command_limits      Kps in [0, 1]; the rate-limited reference not driven out of the joint's limits
//                       (it may start past a soft limit, from the measured angle, and come back);
//   torque_bound        |τ_desired| ≤ the joint's bound B of Eq. 4.4 (max_torque);
//   watchdog_zero_force no command for longer than the watchdog period (plus one tick) → every joint the
//                       watchdog makes limp is in zero-force mode (§5.1);
//   hand_speed          at 100 Hz, the speed of the hand that the arm's reference commands,
//                       ‖J_p θ̇_ref‖, within the HIC-derived limit (§4.6.1; θ̇_ref from the reference's
//                       change over the last tick, on joints driven — angle mode, Kps > 0 — on both).
//
// Violations are counted per invariant and the first is kept; nothing is thrown, nothing allocates
// (the checks run inside the 1 kHz loop). The simulated Domo runs one in every step (SimParams::
// check_invariants); a hardware port can run the same class in its DSP loop.
#include <array>
#include <cstddef>
#include <cstdint>

#include "domo/actuation/joint_controller.hpp"
#include "domo/body/joints.hpp"
#include "domo/safety/speed_limit.hpp"

namespace domo::safety {

enum class Invariant : std::uint8_t { finite_command, command_limits, torque_bound, watchdog_zero_force, hand_speed };
inline constexpr std::size_t kInvariantCount = 5;
const char* toString(Invariant i) noexcept;

struct InvariantViolation {
  Invariant kind = Invariant::finite_command;
  std::int64_t tick = -1;  // the DSP tick (step count) it happened in
  double time = 0.0;       // s
  int joint = -1;          // joint index (joints.hpp order); for hand_speed the arm's first joint
  double value = 0.0;      // what was seen
  double limit = 0.0;      // what it had to stay within
};

struct InvariantMonitorParams {
  double hand_speed_limit = 0.84;     // [m/s] SafetyMonitorParams::hand_speed_limit (§4.6.1)
  double hand_speed_tolerance = 0.1;  // [-] fraction above the limit tolerated (the limits are set at 100 Hz
                                      // from the Jacobian of that tick; the posture moves between updates)
  double command_timeout = 0.1;       // [s] SafetyMonitorParams::command_timeout
  double watchdog_grace = 0.0015;     // [s] beyond the timeout before zero-force must hold (one tick + margin)
  actuation::JointArray<bool> zero_force_on_timeout{};  // SafetyMonitorParams::zero_force_on_timeout
  bool check_hand_speed = true;                         // false when the controller runs without the HIC speed limits
  bool check_watchdog = true;                           // false when no safety monitor filters the commands
};

class InvariantMonitor {
 public:
  /// `controller` gives each joint's limits and bound B (copied).
  InvariantMonitor(const actuation::JointControllerParams& controller, const InvariantMonitorParams& params);

  /// One DSP tick, after JointController::step: `commands` is what the controller ran on, `out` its
  /// result; `last_command` the time the last command arrived (`commanded` false: none yet).
  void checkTick(std::int64_t tick, double now, bool commanded, double last_command,
                 const actuation::JointArray<actuation::JointCommand>& commands,
                 const actuation::JointArray<actuation::JointOutput>& out) noexcept;
  /// The hand speed one arm's reference commands, with its position Jacobian at this tick (call after
  /// checkTick of the same tick).
  void checkHandSpeed(std::int64_t tick, double now, body::Side side, const ArmJacobian& jacobian) noexcept;

  bool ok() const noexcept { return total_ == 0; }
  std::uint64_t ticks() const noexcept { return ticks_; }  // checkTick calls
  std::uint64_t total() const noexcept { return total_; }
  std::uint64_t count(Invariant i) const noexcept { return counts_[static_cast<std::size_t>(i)]; }
  /// The first violation (meaningful when !ok()).
  const InvariantViolation& first() const noexcept { return first_; }
  /// "hand_speed at tick 1234 (1.234 s), joint 0: 0.95 (limit 0.84)" into buf (NUL-terminated, truncated);
  /// "no violation" when ok(). Returns buf.
  const char* describe(char* buf, std::size_t size) const noexcept;
  /// Reference speeds of the last tick [rad/s] (0 where not in angle mode on both ticks).
  const actuation::JointArray<double>& referenceSpeed() const noexcept { return ref_speed_; }
  const InvariantMonitorParams& params() const noexcept { return params_; }

 private:
  void violate(Invariant kind, std::int64_t tick, double now, int joint, double value, double limit) noexcept;

  InvariantMonitorParams params_;
  actuation::JointArray<double> min_angle_{}, max_angle_{}, max_torque_{};
  actuation::JointArray<double> last_ref_{};
  actuation::JointArray<bool> last_angle_mode_{};  // driven on the last tick: angle mode with Kps > 0
  actuation::JointArray<double> ref_speed_{};
  double dt_ = 1e-3;
  std::array<std::uint64_t, kInvariantCount> counts_{};
  std::uint64_t total_ = 0;
  std::uint64_t ticks_ = 0;
  InvariantViolation first_;
};

}  // namespace domo::safety
