#pragma once
// RobotScript: a scripted motion of the simulated robot for demonstrations and tests, used when no
// skill drives it (docs/sim.md "Robot script"). It stands in for the sensorimotor layer: every
// 10 ms it writes per-joint DSP commands {angle, Kps, τ_bias, mode} to the SimRobot — minimum-jerk
// joint-space postures, hand open/close with a grip torque, gaze at a world point, and waiting for
// an object to arrive in the hand.
#include <string>
#include <vector>

#include "domo/actuation/joint_controller.hpp"
#include "domo/sim/scenario.hpp"

namespace domo::sim {

class SimRobot;

struct RobotScriptParams {
  double period = 0.01;           // [s] update period (the 100 Hz sensorimotor layer)
  double arm_stiffness = 0.6;     // Kps of the arms before any posture action
  double head_stiffness = 1.0;    // Kps of the neck, head and eyes
  double hand_stiffness = 1.0;    // Kps of the fingers
  double grasp_distance = 0.045;  // [m] wait_grasp: an object centre this close to the grasp point
  double grasp_speed = 0.08;      // [m/s] ... and moving slower than this
};

class RobotScript {
 public:
  /// Starts from the robot's current joint angles.
  RobotScript(const SimRobot& robot, std::vector<RobotAction> actions, const RobotScriptParams& params = {});

  /// Writes the commands for the robot's current time; call every `period` (or more often).
  void update(SimRobot& robot);

  bool done() const noexcept { return index_ >= actions_.size(); }
  /// Name of the running action ("done" at the end).
  std::string currentAction() const;
  int currentIndex() const noexcept { return static_cast<int>(index_); }
  /// Actions that ended by timeout (wait_grasp without an object).
  int timeouts() const noexcept { return timeouts_; }
  const actuation::JointArray<actuation::JointCommand>& commands() const noexcept { return commands_; }

 private:
  void start(SimRobot& robot, double t);
  void lookAt(const Vec3& p_W);

  RobotScriptParams params_;
  std::vector<RobotAction> actions_;
  std::size_t index_ = 0;
  bool started_ = false;
  double start_time_ = 0.0;
  int timeouts_ = 0;
  actuation::JointArray<double> from_{};
  actuation::JointArray<double> target_{};
  actuation::JointArray<actuation::JointCommand> commands_{};
};

}  // namespace domo::sim
