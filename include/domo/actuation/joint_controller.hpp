#pragma once
// The DSP-layer joint controller for all 29 joints (thesis §5.1 "DSP Layer", §4.3.2): the force
// loop of Eq. 4.2 inside the joint-angle controller of Eq. 4.4.
//
// This is the seam between the DSP layer and the sensorimotor layer (docs/robot-interface.md):
// every 1 ms it takes, per joint, a command {desired angle, stiffness Kps ∈ [0, 1], bias torque,
// mode}, the measured state {angle, velocity, SEA spring torque} and G(Θ), and produces the desired
// joint torque of Eq. 4.4 and, for the 22 SEA joints, the motor command of the force loop of
// Eq. 4.2. The simulated robot runs exactly this inside its 1 kHz physics loop; a hardware port
// runs it on the DSPs. step() is noexcept and does not allocate.
//
// Sign convention of G(Θ): gravity_compensation.hpp — the holding torque of τ = M(Θ)Θ̈ + G(Θ), as
// the body layer computes it; the controller adds it (the thesis's "− G" with the opposite sign
// convention). Units: SI, radians; joint torques in N m.
#include <array>
#include <cstddef>
#include <cstdint>

#include "domo/actuation/angle_controller.hpp"
#include "domo/actuation/force_loop.hpp"
#include "domo/actuation/sea_model.hpp"
#include "domo/body/joints.hpp"

namespace domo::actuation {

template <typename T>
using JointArray = std::array<T, body::kJointCount>;

enum class JointMode : std::uint8_t {
  angle = 0,       // Eq. 4.4 with the commanded Kps and τ_bias (Kps = 0: zero-gravity mode with bias)
  zero_force = 1,  // gravity compensation only: τ = G(Θ); τ_bias ignored, the arm is limp but does not fall
};

/// Per-joint command from the sensorimotor layer (the DSP interface of §5.1).
struct JointCommand {
  double angle = 0.0;        // θ_desired [rad]
  double stiffness = 0.0;    // Kps [-] in [0, 1] (Eq. 4.4); outside the range the command is rejected
  double bias_torque = 0.0;  // τ_bias [N m] added in angle mode (Eq. 4.4)
  JointMode mode = JointMode::zero_force;
};

/// Per-joint measured state from the physical layer.
struct JointMeasurement {
  double angle = 0.0;          // θ [rad] joint angle (potentiometer at the joint)
  double velocity = 0.0;       // θ̇ [rad/s]
  double spring_torque = 0.0;  // SEA spring torque r Ks (X_motor − X_load) [N m]; ignored for non-SEA joints
};

/// Per-joint status bits reported by every step(). Any of the *invalid_* bits means the joint was
/// put in a safe state this tick.
struct JointStatus {
  enum Bits : std::uint16_t {
    ok = 0,
    invalid_command = 1u << 0,   // NaN/Inf in the command, Kps outside [0, 1] or an unknown mode → zero force
    invalid_state = 1u << 1,     // NaN/Inf angle or velocity → zero force; NaN spring torque → motor off
    invalid_gravity = 1u << 2,   // NaN/Inf G(Θ) → the last finite G of this joint is used
    invalid_output = 1u << 3,    // a non-finite result (cannot happen with valid params) → motor off
    angle_clamped = 1u << 4,     // θ_desired was outside the joint limits and was clamped
    speed_limited = 1u << 5,     // the reference moved at the joint speed limit this tick
    torque_saturated = 1u << 6,  // τ_desired was clamped to ±max_torque
    force_saturated = 1u << 7,   // the SEA motor command was clamped to ±max_force
  };
  std::uint16_t bits = ok;

  bool has(Bits b) const noexcept { return (bits & b) != 0; }
  /// True when the joint was put in a safe state (any invalid_* bit).
  bool faulted() const noexcept {
    return (bits & (invalid_command | invalid_state | invalid_gravity | invalid_output)) != 0;
  }
};

/// Per-joint output of one step.
struct JointOutput {
  double desired_torque = 0.0;  // τ_desired [N m] of Eq. 4.4 (after the ±max_torque clamp)
  double motor_command = 0.0;   // SEA: r F_motor of Eq. 4.2 [N m, joint-equivalent motor torque];
                                // stiff joints: the desired torque applied by the motor [N m]
  double motor_force = 0.0;     // SEA: F_motor [N] at the spring (motor shaft torque = F_motor / N); 0 otherwise
  double reference = 0.0;       // the rate-limited reference angle [rad] used in Ep
  JointStatus status{};
};

/// Parameters of one joint: SEA (if any), the Eq. 4.4 gains, the Eq. 4.2 gains, limits.
struct JointParams {
  bool is_sea = true;        // SEA joint (force loop of Eq. 4.2) or stiff motor (torque applied directly)
  SeaParams sea{};           // SEA mechanics (used when is_sea)
  ForceGains force{};        // Eq. 4.2 gains (used when is_sea)
  AngleGains angle{};        // Eq. 4.4 gains
  double max_speed = 1.0;    // [rad/s] joint speed limit applied to the reference (§4.6.1: limited on the DSP)
  double max_torque = 20.0;  // [N m] bound on τ_desired (for SEA joints at most r · max_force)
  double min_angle = -M_PI;  // [rad] lower joint limit; θ_desired is clamped into [min, max] (−inf: none)
  double max_angle = M_PI;   // [rad] upper joint limit (+inf: none, e.g. a continuous joint)
};

struct JointControllerParams {
  double rate_hz = 1000.0;         // [Hz] DSP loop rate (§5.1: 1 kHz)
  JointArray<JointParams> joints;  // per joint, in body::Joint order
};

/// Domo's per-joint parameters (thesis values where given, ours otherwise; table in docs/actuation.md).
JointParams domoJointParams(body::Joint joint);
/// All 29 joints of Domo at 1 kHz.
JointControllerParams domoJointControllerParams();
/// Throws std::invalid_argument naming the joint and the field when a parameter is invalid
/// (non-finite, non-positive where a positive value is needed, joint limits NaN or inverted, ...).
void validate(const JointControllerParams& params);

/// Copies a robot model's joint limits (in body::Joint order, e.g. body::RobotModel's lower, upper,
/// velocity and effort limits from data/domo.urdf) into params: min/max angle, max_speed, and
/// max_torque = min(max_torque, effort). Call validate() (or construct a JointController) afterwards.
void applyModelLimits(JointControllerParams& params, const JointArray<double>& lower, const JointArray<double>& upper,
                      const JointArray<double>& velocity, const JointArray<double>& effort);

class JointController {
 public:
  /// Validates params (throws std::invalid_argument). All joints start in zero-force mode with no
  /// reference; the first angle-mode tick starts the reference from the measured angle.
  explicit JointController(const JointControllerParams& params = domoJointControllerParams());

  /// One 1 kHz tick for all joints. gravity_torque is G(Θ), the holding torque (body layer). Never
  /// throws, never allocates; invalid inputs put the joint in a safe state and set its status.
  void step(const JointArray<JointCommand>& commands, const JointArray<JointMeasurement>& state,
            const JointArray<double>& gravity_torque, JointArray<JointOutput>& out) noexcept;

  /// Clears all controller state (references, integrals, force-loop derivatives, last G).
  void reset() noexcept;

  /// Changes a joint's active speed limit [rad/s] at run time (e.g. from the safety monitor); params()
  /// keeps the configured (nominal) limit. Returns false and changes nothing for a non-finite or
  /// non-positive limit or a bad index.
  bool setSpeedLimit(std::size_t joint, double max_speed) noexcept;
  double speedLimit(std::size_t joint) const noexcept { return angle_[joint].maxSpeed(); }

  /// The configured parameters (speed limits as configured, not as changed by setSpeedLimit).
  const JointControllerParams& params() const noexcept { return params_; }
  double dt() const noexcept { return dt_; }
  const JointAngleController& angleController(std::size_t joint) const noexcept { return angle_[joint]; }
  const SeaForceLoop& forceLoop(std::size_t joint) const noexcept { return force_[joint]; }

 private:
  JointControllerParams params_;
  double dt_;
  JointArray<JointAngleController> angle_{};
  JointArray<SeaForceLoop> force_{};
  JointArray<double> last_gravity_{};
};

/// One joint's step, the same code JointController::step runs per joint (exposed for the single-SEA
/// test rig and benchmarks). State is the joint's angle controller, force loop and last finite G.
JointOutput stepJoint(const JointParams& params, const JointCommand& command, const JointMeasurement& state,
                      double gravity_torque, JointAngleController& angle, SeaForceLoop& force,
                      double& last_gravity) noexcept;

}  // namespace domo::actuation
