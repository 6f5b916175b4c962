#pragma once
// FaultInjector: a robot::Robot decorator that puts faults between the skills and any robot (the
// simulated Domo or hardware), for the fault suite (docs/reliability.md "Faults"). The faults are set
// between cycles and act on what passes through the interface:
//
//   commands   lost (nothing reaches the robot: its DSP watchdog must put the arms in zero-force mode,
//              thesis §5.1), or a dead joint (its commands replaced by zero-force mode: the actuator
//              gives no torque beyond gravity compensation);
//   readings   per joint: NaN, frozen at the value of the fault's onset, Gaussian noise (σ), a bias;
//   cameras    per eye: frames dropped (with a probability), delivered late (k frames behind, with their
//              own capture stamps and joint angles), duplicated (every new frame delivered twice), frozen
//              (the image stops changing while index and stamp go on), black, or stopped (no new frame);
//   microphone stopped (no samples) or clipped (samples saturated at a level).
//
// readState and command stay allocation-free (the 100 Hz loop calls them); grabFrame copies images.
// Randomness (noise, drops) is seeded.
#include <array>
#include <cstdint>
#include <deque>
#include <random>

#include "domo/robot/camera_frame.hpp"
#include "domo/robot/robot.hpp"

namespace domo::robot {

enum class ReadingFault : std::uint8_t { none, nan, frozen, noise, bias };
enum class FrameFault : std::uint8_t { none, drop, late, duplicate, frozen, black, stopped };
enum class AudioFault : std::uint8_t { none, stopped, clipped };
const char* toString(ReadingFault f) noexcept;
const char* toString(FrameFault f) noexcept;
const char* toString(AudioFault f) noexcept;

struct FaultCounts {
  std::uint64_t commands_lost = 0;     // commands not forwarded (communication loss)
  std::uint64_t dead_commands = 0;     // joint commands replaced by zero-force mode (dead joints)
  std::uint64_t readings_faulted = 0;  // state reads with at least one faulted joint
  std::uint64_t frames_withheld = 0;   // new frames dropped, held back, or not delivered (stopped)
  std::uint64_t frames_altered = 0;    // frames delivered late, duplicated, frozen or black
  std::uint64_t audio_faulted = 0;     // audio reads stopped or clipped
};

class FaultInjector final : public Robot {
 public:
  /// `inner` must outlive the injector; commands are checked against its limits.
  explicit FaultInjector(Robot& inner, std::uint64_t seed = 1);

  // --- set between cycles ---------------------------------------------------------------------
  void setCommandLoss(bool lost) noexcept { commands_lost_ = lost; }
  void setDeadJoint(Joint j, bool dead) noexcept;
  /// `value`: σ for noise, the offset for bias (rad, rad/s and N m alike); ignored otherwise.
  void setReadingFault(Joint j, ReadingFault f, double value = 0.0) noexcept;
  /// `drop_probability` for drop; `late_frames` for late (≥ 1).
  void setFrameFault(Eye eye, FrameFault f, double drop_probability = 0.5, int late_frames = 3);
  void setAudioFault(AudioFault f, double clip_level = 0.1) noexcept;
  /// Every fault off.
  void clearAll() noexcept;

  const FaultCounts& counts() const noexcept { return counts_; }
  Robot& inner() noexcept { return inner_; }

 protected:
  Status doReadState(RobotState& out) noexcept override;
  Status doCommand(const RobotCommand& cmd) noexcept override;
  Status doGrabFrame(Eye eye, CameraFrame& out) override;
  Status doGrabStereo(StereoFrame& out) override;
  Status doReadAudio(AudioChunk& out) noexcept override;
  Status doSay(std::string_view utterance) noexcept override;
  bool doSpeaking() const noexcept override;

 private:
  struct JointFault {
    ReadingFault kind = ReadingFault::none;
    double value = 0.0;
    bool captured = false;  // frozen: the onset's values are held
    double angle = 0.0, velocity = 0.0, torque = 0.0;
  };
  struct EyeFault {
    FrameFault kind = FrameFault::none;
    double drop_probability = 0.5;
    int late_frames = 3;
    std::int64_t inner_index = -1;  // the newest frame seen from the robot
    std::int64_t out_index = -1;    // the index of what was last delivered (duplicate: renumbered)
    bool has_last = false;
    CameraFrame last;                // the frame last delivered
    cv::Mat frozen_image;            // frozen: the image held
    std::deque<CameraFrame> queue;   // late: frames waiting
    bool duplicate_pending = false;  // duplicate: the last frame is delivered once more
  };

  Robot& inner_;
  std::mt19937_64 rng_;
  bool commands_lost_ = false;
  std::uint32_t dead_mask_ = 0;
  std::array<JointFault, kJointCount> joints_{};
  std::array<EyeFault, 2> eyes_{};
  AudioFault audio_ = AudioFault::none;
  double clip_level_ = 0.1;
  FaultCounts counts_;
  RobotCommand relay_;
};

}  // namespace domo::robot
