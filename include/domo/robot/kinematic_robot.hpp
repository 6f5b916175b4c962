#pragma once
// KinematicRobot: a TEST DOUBLE of the robot interface, not a model of Domo. Commands are tracked
// perfectly — an angle-mode joint is at its commanded angle at the next step, a zero-force joint
// stays where it is — and every sensor value is scripted: SEA torques, the head gyro, camera
// images and poses, microphone samples. It lets module logic be tested without physics; the
// MuJoCo SimRobot (domo::sim) is the simulated robot. docs/robot-interface.md.
//
// Time: it is a domo::Steppable; attach it to the SteppedClock of a Slate process and every quantum
// advances it (the same time model as the SimRobot). advance() does not allocate; scripts are
// called from it and must not allocate either if the caller's tick is to stay allocation-free.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "domo/core/clock.hpp"
#include "domo/robot/camera_frame.hpp"
#include "domo/robot/robot.hpp"

namespace domo::robot {

struct KinematicRobotParams {
  CommandLimits limits{};                           // command limits (the interface layer's checks)
  JointVector initial_angle = JointVector::Zero();  // joint angles at t = 0, rad
  vision::CameraIntrinsics camera{};                // intrinsics of both eyes
  double eye_baseline = 0.07;                       // distance between the eyes, m (ours)
  Vec3 head_position = Vec3(0.0, 0.0, 1.3);  // midpoint of the eyes in {W} for the default camera poses, m (ours)
  double camera_rate = 30.0;                 // frames per second (§5.1: 30 Hz pairs)
  int audio_sample_rate = 16000;             // microphone sample rate, Hz
  std::size_t spoken_capacity = 256;         // utterances remembered for inspection
};

class KinematicRobot final : public Robot, public Steppable {
 public:
  explicit KinematicRobot(const KinematicRobotParams& params = {});

  // --- scripts (setup time) -----------------------------------------------------------------------
  /// SEA torques sensed at time t (external forces on the arms, a grasped object's weight, a person
  /// touching the hand). Default: zero.
  using TorqueScript = std::function<void(double t, const RobotState& state, JointVector& torque)>;
  void setTorqueScript(TorqueScript s) { torque_script_ = std::move(s); }
  /// Head angular velocity at time t. Default: the head joints' velocities about x/y/z are ignored
  /// and the gyro reads zero.
  using GyroScript = std::function<Vec3(double t, const RobotState& state)>;
  void setGyroScript(GyroScript s) { gyro_script_ = std::move(s); }
  /// Fill the image (and, if wanted, T_W_C) of a frame captured at time t. Default: mid-grey
  /// images and fixed eye poses looking along +x of {W} from params.head_position.
  using CameraScript = std::function<void(double t, Eye eye, const RobotState& state, CameraFrame& frame)>;
  void setCameraScript(CameraScript s) { camera_script_ = std::move(s); }
  /// Fill n microphone samples starting at time t. Default: silence.
  using AudioScript = std::function<void(double t, std::int16_t* samples, std::size_t n)>;
  void setAudioScript(AudioScript s) { audio_script_ = std::move(s); }
  /// Move joints (e.g. a person moving a limp arm). Setup or between steps.
  void setAngles(const JointVector& angles) noexcept { state_.angle = angles; }

  // --- Steppable ----------------------------------------------------------------------------------
  void advance(std::int64_t t_ns, std::int64_t dt_ns) noexcept override;

  // --- inspection ---------------------------------------------------------------------------------
  double time() const noexcept { return nsToSeconds(now_ns_); }
  const RobotState& trueState() const noexcept { return state_; }
  /// The last accepted command of every joint.
  const JointArray<JointCommand>& commands() const noexcept { return commands_; }
  /// How many accepted commands named each joint.
  const JointArray<std::uint64_t>& commandCounts() const noexcept { return command_counts_; }
  /// What was said, oldest first (allocates: call outside the tick).
  std::vector<std::string> spoken() const;
  std::uint64_t framesCaptured() const noexcept { return frames_; }
  /// The default pose of an eye camera ({C}: x right, y down, z along the optical axis = +x of {W}).
  Iso3 defaultCameraPose(Eye eye) const noexcept;

 protected:
  Status doReadState(RobotState& out) noexcept override;
  Status doCommand(const RobotCommand& cmd) noexcept override;
  Status doGrabFrame(Eye eye, CameraFrame& out) override;
  Status doReadAudio(AudioChunk& out) noexcept override;
  Status doSay(std::string_view utterance) noexcept override;
  bool doSpeaking() const noexcept override;

 private:
  KinematicRobotParams params_;
  std::int64_t now_ns_ = 0;
  RobotState state_;
  std::uint64_t last_read_sequence_ = 0;
  bool read_once_ = false;
  JointArray<JointCommand> commands_{};
  JointArray<std::uint64_t> command_counts_{};
  TorqueScript torque_script_;
  GyroScript gyro_script_;
  CameraScript camera_script_;
  AudioScript audio_script_;
  std::int64_t audio_read_ns_ = 0;
  std::uint64_t frames_ = 0;
  std::vector<Utterance> spoken_;  // reserved at construction
  std::int64_t speaking_until_ns_ = 0;
};

}  // namespace domo::robot
