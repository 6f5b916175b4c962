#pragma once
// The physics + DSP stage of SimRobot's tick (internal to domo::sim; pipeline in docs/sim.md):
// the physical layer and the DSP layer of thesis §5.1 (Fig. 5-1). Owns the MuJoCo world (model
// and data), the SEA motors integrated in code (sea_physics.hpp), the robot model used for G(Θ)
// and the DSPs: safety::SafetyMonitor and actuation::JointController at the physics rate (1 kHz).
// measure() and step() do not allocate.
#include <array>
#include <cstdint>
#include <vector>

#include "domo/actuation/joint_controller.hpp"
#include "domo/body/joints.hpp"
#include "domo/body/kinematics.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/types.hpp"
#include "domo/robot/types.hpp"
#include "domo/safety/invariant_monitor.hpp"
#include "domo/safety/safety_monitor.hpp"
#include "domo/sim/scenario.hpp"
#include "domo/sim/sim_params.hpp"
#include "sea_physics.hpp"
#include "world.hpp"

namespace domo::sim::detail {

/// Adds `added` new violations of `monitor` to the process-wide tally (sim/invariants.hpp); the first
/// violation of the process is kept as text. Lock-free and allocation-free.
void reportInvariantViolations(const safety::InvariantMonitor& monitor, std::uint64_t added) noexcept;

class Physics {
 public:
  /// Builds the world of `scenario` around `model` (which must have Domo's 29 actuated joints),
  /// checks `params` (std::invalid_argument naming the field) and places the robot in the
  /// scenario's initial posture. Keeps a reference to `params`.
  Physics(const body::RobotModel& model, const Scenario& scenario, const SimParams& params);
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  // ---- the tick (SimRobot::Impl::tick) ----
  /// The DSPs sample the joints: angle (with the head encoders' calibration offsets,
  /// SimParams::calibration), velocity and SEA spring torque.
  void measure() noexcept;
  /// One step at time t (the tick's start): the DSP layer (G(Θ), the safety monitor with the
  /// 100 Hz HIC speed limits, the joint controller), then the physical layer (SEA springs and
  /// motors, motor torques of the stiff joints, mj_step); time advances one step and the joints
  /// are sampled again.
  void step(double t) noexcept;
  /// mj_forward at the current state, then measure() (setup time).
  void refresh() noexcept;

  // ---- commands: the DSP seam ----
  /// Stores the masked joints' commands and feeds the command watchdog (validated by the caller).
  void command(const robot::RobotCommand& cmd) noexcept;
  const actuation::JointArray<actuation::JointCommand>& commands() const noexcept { return commands_; }
  /// Sets qpos (zero velocity, mimic joints following) and relaxes the motors onto gravity.
  void setPosture(const actuation::JointArray<double>& q);

  // ---- time ----
  std::int64_t steps() const noexcept { return steps_; }
  double time() const noexcept { return static_cast<double>(steps_) * dt_; }
  double dt() const noexcept { return dt_; }
  std::int64_t dtNs() const noexcept { return dt_ns_; }

  // ---- state ----
  const actuation::JointArray<actuation::JointMeasurement>& measurements() const noexcept { return meas_; }
  /// The joints as measured in the state mjData's link and camera poses show: mj_step leaves
  /// them at the step's start, so after step() these are the measurements the DSPs sampled
  /// before it (after setPosture() and refresh(), the current ones). What a rendered frame shows.
  const actuation::JointArray<actuation::JointMeasurement>& renderedMeasurements() const noexcept {
    return rendered_meas_;
  }
  const actuation::JointArray<actuation::JointOutput>& outputs() const noexcept { return out_; }
  const actuation::JointArray<double>& gravity() const noexcept { return gravity_; }
  const SeaPhysics& sea() const noexcept { return sea_; }
  bool watchdogExpired() const noexcept { return watchdog_expired_; }
  /// The safety invariants checked every step (SimParams::check_invariants).
  const safety::InvariantMonitor& invariants() const noexcept { return invariants_; }
  std::size_t instabilities() const noexcept { return instabilities_; }
  /// Head angular velocity in the head frame [rad/s] (zero without a head link).
  Vec3 headGyro() const noexcept;
  const body::RobotModel& model() const noexcept { return model_; }
  World& world() noexcept { return world_; }
  const World& world() const noexcept { return world_; }

 private:
  struct MimicJoint {
    int qpos = -1;
    std::size_t master = 0;
    double multiplier = 1.0;
    double offset = 0.0;
  };

  /// G(Θ) at the measured angles (the DSP's view, `measured`) or at the true ones (placing the springs).
  void computeGravity(bool measured) noexcept;
  void updateSpeedLimits() noexcept;
  void checkInvariants(double t) noexcept;

  const SimParams& params_;
  body::RobotModel model_;
  body::RobotData data_;
  VecX q29_;
  World world_;
  actuation::JointControllerParams ctrl_params_;
  actuation::JointController controller_;
  safety::SafetyMonitor safety_;
  safety::InvariantMonitor invariants_;
  std::uint64_t invariants_reported_ = 0;  // violations already added to the process-wide tally
  SeaPhysics sea_;
  actuation::JointArray<actuation::JointCommand> commands_{};
  actuation::JointArray<actuation::JointCommand> filtered_{};
  actuation::JointArray<actuation::JointMeasurement> meas_{};
  actuation::JointArray<actuation::JointMeasurement> rendered_meas_{};
  actuation::JointArray<double> gravity_{};
  actuation::JointArray<actuation::JointOutput> out_{};
  std::vector<MimicJoint> mimics_;
  body::Matrix6X arm_jacobian_;                  // workspace of the 100 Hz HIC speed limit
  std::array<safety::ArmJacobian, 2> arm_jp_{};  // each arm's position Jacobian at the last 100 Hz update
  std::array<const body::Chain*, 2> arm_chain_{};
  std::array<safety::ArmVector, 2> nominal_arm_speed_{};
  std::int64_t steps_ = 0;
  std::int64_t dt_ns_ = 1000000;
  double dt_ = 1e-3;
  bool watchdog_expired_ = true;
  std::size_t instabilities_ = 0;
  int bad_qacc_seen_ = 0;
  int head_body_ = -1;
};

}  // namespace domo::sim::detail
