#pragma once
// The robot across processes (thesis §5.1: the DSP layer and the behavior processes ran on
// different machines; docs/ports.md, "The robot in another process"). RobotServer serves a
// robot::Robot — the SimRobot, a KinematicRobot, a hardware port — on two ports: its joint state out
// (sensor_msgs/JointState), joint commands in (domo_msgs/JointCommand). RemoteRobot is a
// robot::Robot whose state and commands are those ports, so a behavior process runs its RobotBridge
// and skills on it unchanged, on any Transport.
//
// What crosses: joint angles, velocities and SEA torques, the stamp, and per-joint commands
// {angle, Kps, τ_bias, mode}. Not carried (RemoteRobot reports zeros / no_estimate): the head gyro,
// the zero-force watchdog flag, camera frames, audio and speech.
#include <cstdint>
#include <memory>
#include <string>

#include "domo/ports/messages.hpp"
#include "domo/robot/robot.hpp"
#include "domo/slate/port.hpp"

namespace domo::ports {

/// The state's joints, in joints.hpp order and by name; the stamp goes as the port stamp.
void toJointState(const robot::RobotState& state, JointState& out) noexcept;
/// Angles, velocities and torques of Domo's joints from a JointState that names each of them once,
/// in any order (other fields of `out` are left). False, `out` untouched, if a joint is missing,
/// named twice, or a name is not Domo's.
bool fromJointState(const JointState& msg, robot::RobotState& out) noexcept;
/// The commanded joints of `cmd` (its mask), by name.
void toJointCommands(const robot::RobotCommand& cmd, JointCommands& out) noexcept;
/// The command of the named joints (mask set for them). False, `out` untouched, for an unknown or
/// repeated name or a mode other than angle (0) and zero force (1).
bool fromJointCommands(const JointCommands& msg, robot::RobotCommand& out) noexcept;

inline std::int64_t stampNs(double stamp_s) noexcept {
  return static_cast<std::int64_t>(stamp_s * 1e9 + (stamp_s >= 0 ? 0.5 : -0.5));
}

struct RobotLinkTopics {
  std::string state = "robot/joint_state";
  std::string commands = "robot/joint_commands";
};

/// Serves a robot on ports (in the robot's process). Setup throws what the transport throws.
class RobotServer {
 public:
  RobotServer(robot::Robot& robot, slate::Transport& transport, const RobotLinkTopics& topics = {});
  ~RobotServer();
  RobotServer(const RobotServer&) = delete;
  RobotServer& operator=(const RobotServer&) = delete;

  /// Apply every command received since the last step (each checked by the robot's interface
  /// layer), then publish the robot's state if it has a new one. Never allocates or throws.
  void step() noexcept;

  std::uint64_t statesPublished() const noexcept { return published_; }
  std::uint64_t commandsApplied() const noexcept { return applied_; }
  /// Commands refused: unknown joint names or modes, or rejected by the robot's checks.
  std::uint64_t commandsRefused() const noexcept { return refused_; }
  slate::PortLink commandLink() const noexcept;

 private:
  robot::Robot& robot_;
  std::unique_ptr<slate::OutPort<JointState>> state_out_;
  std::unique_ptr<slate::InPort<JointCommands>> commands_in_;
  std::unique_ptr<robot::RobotState> state_;
  std::unique_ptr<JointState> js_;
  std::unique_ptr<JointCommands> jc_;
  std::unique_ptr<robot::RobotCommand> cmd_;
  std::uint64_t published_ = 0, applied_ = 0, refused_ = 0;
};

/// A robot in another process, reached through ports.
class RemoteRobot final : public robot::Robot {
 public:
  RemoteRobot(slate::Transport& transport, const RobotLinkTopics& topics = {},
              const robot::CommandLimits& limits = robot::CommandLimits{});
  ~RemoteRobot() override;

  /// The state port's link: whether the robot's process is there (docs/ports.md, "QoS").
  slate::PortLink stateLink() const noexcept;
  /// States discarded because their joints were not Domo's.
  std::uint64_t malformedStates() const noexcept { return malformed_; }

 protected:
  /// The newest state received: ok, stale (nothing new since the last read: the last state again),
  /// no_estimate (nothing yet). A new sequence number for every state received.
  Status doReadState(robot::RobotState& out) noexcept override;
  /// Sent as one JointCommands message (Status::invalid_input if the port refused it).
  Status doCommand(const robot::RobotCommand& cmd) noexcept override;

 private:
  std::unique_ptr<slate::InPort<JointState>> state_in_;
  std::unique_ptr<slate::OutPort<JointCommands>> commands_out_;
  std::unique_ptr<JointState> js_;
  std::unique_ptr<JointCommands> jc_;
  std::unique_ptr<robot::RobotState> last_;
  bool have_ = false;
  std::uint64_t malformed_ = 0;
};

}  // namespace domo::ports
