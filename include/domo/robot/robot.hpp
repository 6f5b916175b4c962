#pragma once
// Robot: the pluggable robot interface, the DSP-level seam of thesis §5.1 (docs/robot-interface.md).
// Read a time-stamped joint state, write per-joint commands {angle, Kps, τ_bias, mode}, get camera
// frames with the camera pose at capture, read microphone samples, speak. Implementations: the
// MuJoCo SimRobot (domo::sim), the KinematicRobot test double, and a hardware port a user writes.
//
// The public methods are the "interface layer": they validate what goes down (commands with NaN or
// out-of-range values are rejected with a status and never reach the implementation) and count what
// happens; an implementation overrides the protected do* methods. Everything except grabFrame /
// grabStereo (which may allocate image buffers the first time) is noexcept and must not allocate,
// so it can be called from a Slate tick. Calls come from one thread (the process that owns the
// robot); an implementation that talks to hardware threads synchronises internally.
//
// Slate integration (resources owned through arbitrators, the state imported into a process, time)
// is RobotBridge (robot_bridge.hpp).
#include <cstdint>
#include <string_view>

#include "domo/core/status.hpp"
#include "domo/robot/types.hpp"

namespace domo::robot {

struct CameraFrame;
struct StereoFrame;

class Robot {
 public:
  /// Commands are checked against `limits` (throws std::invalid_argument if they are invalid).
  explicit Robot(const CommandLimits& limits = CommandLimits{});
  virtual ~Robot();
  Robot(const Robot&) = delete;
  Robot& operator=(const Robot&) = delete;

  // --- state in ---------------------------------------------------------------------------------
  /// The latest joint state. Status::ok, Status::stale (no new snapshot since the last call),
  /// Status::no_estimate (nothing yet) or Status::invalid_input (the robot reported non-finite
  /// values; the values are written but must not be used).
  Status readState(RobotState& out) noexcept;

  // --- commands out -----------------------------------------------------------------------------
  /// Send the commanded joints of `cmd`. Every commanded joint is checked first; if any is invalid
  /// the whole command is rejected (nothing is forwarded) and the check says which joint and why.
  CommandCheck command(const RobotCommand& cmd) noexcept;
  const CommandLimits& limits() const noexcept { return limits_; }
  std::uint64_t commandsSent() const noexcept { return sent_; }
  std::uint64_t commandsRejected() const noexcept { return rejected_; }
  const CommandCheck& lastRejection() const noexcept { return last_rejection_; }

  // --- cameras ----------------------------------------------------------------------------------
  /// The latest frame of one eye (Status::no_estimate if the robot has no camera or no frame yet).
  Status grabFrame(Eye eye, CameraFrame& out);
  /// The latest synchronised pair.
  Status grabStereo(StereoFrame& out);

  // --- audio --------------------------------------------------------------------------------------
  /// Microphone samples received since the last call (Status::no_estimate: no microphone).
  Status readAudio(AudioChunk& out) noexcept;
  /// Start speaking `utterance` (Status::invalid_input if empty; no_estimate: no speaker).
  Status say(std::string_view utterance) noexcept;
  /// True while speech output is playing.
  bool speaking() const noexcept { return doSpeaking(); }

 protected:
  virtual Status doReadState(RobotState& out) noexcept = 0;
  /// Receives only commands whose every commanded joint passed checkCommand.
  virtual Status doCommand(const RobotCommand& cmd) noexcept = 0;
  virtual Status doGrabFrame(Eye eye, CameraFrame& out);
  /// Default: the two eyes one after the other.
  virtual Status doGrabStereo(StereoFrame& out);
  virtual Status doReadAudio(AudioChunk& out) noexcept;
  virtual Status doSay(std::string_view utterance) noexcept;
  virtual bool doSpeaking() const noexcept { return false; }

 private:
  CommandLimits limits_;
  std::uint64_t sent_ = 0;
  std::uint64_t rejected_ = 0;
  CommandCheck last_rejection_;
};

}  // namespace domo::robot
