#pragma once
// The data that crosses the robot interface (docs/robot-interface.md): per-joint commands down to
// the DSP layer, the time-stamped joint state up, the resources that Slate arbitrates, microphone
// samples and speech. The interface sits between the DSP and sensorimotor layers of thesis §5.1
// (Fig. 5-1): per joint a desired angle, a stiffness Kps ∈ [0, 1] and a bias torque (Eq. 4.4), the
// interface Domo's DSPs offered. The command type is the DSP layer's own (actuation::JointCommand),
// so a simulated or hardware DSP takes it unchanged. Camera frames are in camera_frame.hpp (OpenCV).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "domo/actuation/joint_controller.hpp"
#include "domo/body/joints.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::robot {

using body::Joint;
using body::kJointCount;
using body::Side;
/// Per-joint command {angle [rad], stiffness Kps ∈ [0, 1], bias_torque [N m], mode}.
using actuation::JointCommand;
/// angle: Eq. 4.4 with Kps and τ_bias (Kps = 0 is zero-gravity mode); zero_force: limp, gravity
/// compensated.
using actuation::JointMode;
template <typename T>
using JointArray = actuation::JointArray<T>;

inline constexpr double kPi = 3.14159265358979323846;

/// One value per joint, in joints.hpp order.
using JointVector = Eigen::Matrix<double, static_cast<int>(kJointCount), 1>;

/// The time-stamped proprioceptive state (thesis §5.1: "a coherent snapshot of the proprioceptive
/// data coming from the DSPs").
struct RobotState {
  double stamp = 0.0;                          // capture time on the robot clock, s
  std::uint64_t sequence = 0;                  // increments with every new snapshot
  JointVector angle = JointVector::Zero();     // θ per joint, rad
  JointVector velocity = JointVector::Zero();  // θ̇ per joint, rad/s
  JointVector torque = JointVector::Zero();    // SEA spring torque per joint, N m (0 for the 7 stiff head joints)
  Vec3 head_gyro = Vec3::Zero();               // head angular velocity in the head frame, rad/s (§4.5.1)
  bool zero_force_watchdog = false;            // true while the DSPs hold the arms in zero-force mode (§5.1)
};

/// Commands for some joints: joints whose bit is set in `mask` are commanded; the others keep
/// their last command.
struct RobotCommand {
  JointArray<JointCommand> joints{};
  std::uint32_t mask = 0;  // bit i: joint i (joints.hpp order) is commanded

  void set(Joint j, const JointCommand& c) noexcept {
    joints[body::index(j)] = c;
    mask |= 1u << body::index(j);
  }
  bool commands(Joint j) const noexcept { return (mask >> body::index(j)) & 1u; }
  void clear() noexcept { mask = 0; }
};
static_assert(kJointCount <= 32, "RobotCommand::mask holds one bit per joint");

/// Limits against which every command is checked before it reaches a robot.
struct CommandLimits {
  JointVector angle_min = JointVector::Constant(-kPi);   // lowest commandable angle per joint, rad
  JointVector angle_max = JointVector::Constant(kPi);    // highest commandable angle per joint, rad
  JointVector max_bias_torque = defaultMaxBiasTorque();  // largest |τ_bias| per joint, N m

  /// ±π for every joint and max |τ_bias| of 20 N m (arms), 2 N m (hands), 5 N m (head) (ours: the
  /// thesis gives no torque limits).
  static JointVector defaultMaxBiasTorque() noexcept {
    JointVector t;
    for (std::size_t i = 0; i < kJointCount; ++i) {
      const auto j = static_cast<Joint>(i);
      t[static_cast<Eigen::Index>(i)] = body::isArm(j) ? 20.0 : body::isHand(j) ? 2.0 : 5.0;
    }
    return t;
  }
  /// The robot model's joint limits (URDF lower/upper) and effort limits as the bias bound.
  static CommandLimits fromModel(const body::RobotModel& model);
  /// Throws std::invalid_argument naming the joint when a limit is NaN, min > max or a torque < 0.
  void validate() const;
};

/// Why a command was rejected.
struct CommandCheck {
  Status status = Status::ok;  // ok, or invalid_input
  int joint = -1;              // first offending joint (joints.hpp index), -1 if none
  std::string_view problem{};  // what was wrong (static text)
  bool ok() const noexcept { return status == Status::ok; }
};

/// Check one joint's command: finite values, angle within limits, Kps ∈ [0, 1], |τ_bias| within
/// limits, a known mode. Never throws or allocates.
CommandCheck checkCommand(Joint j, const JointCommand& c, const CommandLimits& limits) noexcept;
/// Check every commanded joint of `cmd`; the first problem found.
CommandCheck checkCommand(const RobotCommand& cmd, const CommandLimits& limits) noexcept;

// --- resources ---------------------------------------------------------------------------------

/// What Slate arbitrates: two modules can never command one arm in one cycle (docs/robot-interface.md).
enum class Resource : std::uint8_t { right_arm, left_arm, right_hand, left_hand, head, voice };
inline constexpr std::size_t kResourceCount = 6;
inline constexpr std::array<Resource, kResourceCount> kResources = {Resource::right_arm,  Resource::left_arm,
                                                                    Resource::right_hand, Resource::left_hand,
                                                                    Resource::head,       Resource::voice};

/// "RightArm", "LeftArm", "RightHand", "LeftHand", "Head", "Voice" (arbitrator names).
std::string_view name(Resource r) noexcept;
inline constexpr Resource arm(Side s) noexcept { return s == Side::right ? Resource::right_arm : Resource::left_arm; }
inline constexpr Resource hand(Side s) noexcept {
  return s == Side::right ? Resource::right_hand : Resource::left_hand;
}

/// The joints a resource commands: [first, first + count) in joints.hpp order (count 0: voice).
struct JointRange {
  std::size_t first = 0;
  std::size_t count = 0;
};
inline constexpr JointRange joints(Resource r) noexcept {
  switch (r) {
    case Resource::right_arm: return {body::armBegin(Side::right), body::kArmDof};
    case Resource::left_arm: return {body::armBegin(Side::left), body::kArmDof};
    case Resource::right_hand: return {body::handBegin(Side::right), body::kHandDof};
    case Resource::left_hand: return {body::handBegin(Side::left), body::kHandDof};
    case Resource::head: return {body::kHeadBegin, body::kHeadDof};
    case Resource::voice: return {0, 0};
  }
  return {0, 0};
}

/// The command of one joint group (what a module writes to a resource's wire).
template <std::size_t N>
struct GroupCommand {
  std::array<JointCommand, N> joints{};
};
using ArmCommand = GroupCommand<body::kArmDof>;    // shoulder pitch, roll, yaw, elbow, wrist roll, pitch
using HandCommand = GroupCommand<body::kHandDof>;  // finger0..2, spread
// neck pan, pitch, roll, head roll, pitch, eye tilt, eye pans, eyelids
using HeadCommand = GroupCommand<body::kHeadDof>;

/// A phrase for the voice resource; a new sequence number is a new utterance.
struct Utterance {
  static constexpr std::size_t kCapacity = 128;
  std::uint32_t sequence = 0;          // 0: nothing to say
  std::array<char, kCapacity> text{};  // NUL-terminated

  /// Set the text and advance the sequence; false (unchanged) if it does not fit.
  bool say(std::string_view s) noexcept {
    if (s.size() >= kCapacity) return false;
    for (std::size_t i = 0; i < s.size(); ++i) text[i] = s[i];
    text[s.size()] = '\0';
    ++sequence;
    return true;
  }
  std::string_view view() const noexcept { return std::string_view(text.data()); }
};

// --- audio -------------------------------------------------------------------------------------

/// Microphone samples (16-bit mono) received since the last read.
struct AudioChunk {
  static constexpr std::size_t kCapacity = 4096;  // 256 ms at 16 kHz
  double stamp = 0.0;                             // time of the first sample, s (robot clock)
  int sample_rate = 16000;                        // Hz
  std::size_t count = 0;                          // valid samples
  std::array<std::int16_t, kCapacity> samples{};
};

// --- cameras (the frame itself is in camera_frame.hpp) -------------------------------------------

enum class Eye : std::uint8_t { right = 0, left = 1 };
inline constexpr std::string_view name(Eye e) noexcept { return e == Eye::right ? "right" : "left"; }

}  // namespace domo::robot
