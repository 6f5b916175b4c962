#pragma once
// Domo's 29 joints (thesis Fig. 4-1, §4.3-4.5; docs/body-model.md): two 6-DOF arms, two 4-DOF hands and a
// 9-DOF head. The order below is the index order of every joint vector in libdomo (robot state,
// commands, the URDF model's actuated joints). The names are the joint names in data/domo.urdf.
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace domo::body {

inline constexpr std::size_t kJointCount = 29;
inline constexpr std::size_t kArmDof = 6;
inline constexpr std::size_t kHandDof = 4;
inline constexpr std::size_t kHeadDof = 9;

enum class Side { right = 0, left = 1 };

enum class Joint : std::size_t {
  // Right arm (§4.3.1, Fig. 4-5): shoulder pitch/roll (differential), shoulder yaw, elbow pitch,
  // wrist roll and pitch (cable-driven through the elbow).
  right_shoulder_pitch = 0,
  right_shoulder_roll,
  right_shoulder_yaw,
  right_elbow_pitch,
  right_wrist_roll,
  right_wrist_pitch,
  left_shoulder_pitch,
  left_shoulder_roll,
  left_shoulder_yaw,
  left_elbow_pitch,
  left_wrist_roll,
  left_wrist_pitch,
  // Hands (§4.4.1): three top-knuckle SEAs and the symmetric spread of two fingers.
  right_finger0,
  right_finger1,
  right_finger2,
  right_spread,
  left_finger0,
  left_finger1,
  left_finger2,
  left_spread,
  // Head (§4.5.1, Fig. 4-11): 3-DOF neck (pan + SEA universal joint), head roll and tilt
  // (differential), shared eye tilt, two eye pans, eyelids.
  neck_pan,
  neck_pitch,
  neck_roll,
  head_roll,
  head_pitch,
  eye_tilt,
  right_eye_pan,
  left_eye_pan,
  eyelids,
};

inline constexpr std::size_t index(Joint j) noexcept { return static_cast<std::size_t>(j); }

inline constexpr std::array<std::string_view, kJointCount> kJointNames = {
    "right_shoulder_pitch",
    "right_shoulder_roll",
    "right_shoulder_yaw",
    "right_elbow_pitch",
    "right_wrist_roll",
    "right_wrist_pitch",
    "left_shoulder_pitch",
    "left_shoulder_roll",
    "left_shoulder_yaw",
    "left_elbow_pitch",
    "left_wrist_roll",
    "left_wrist_pitch",
    "right_finger0",
    "right_finger1",
    "right_finger2",
    "right_spread",
    "left_finger0",
    "left_finger1",
    "left_finger2",
    "left_spread",
    "neck_pan",
    "neck_pitch",
    "neck_roll",
    "head_roll",
    "head_pitch",
    "eye_tilt",
    "right_eye_pan",
    "left_eye_pan",
    "eyelids",
};

inline constexpr std::string_view name(Joint j) noexcept { return kJointNames[index(j)]; }

inline std::optional<Joint> jointFromName(std::string_view n) noexcept {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (kJointNames[i] == n) return static_cast<Joint>(i);
  }
  return std::nullopt;
}

/// First joint index of an arm / hand, and of the head.
inline constexpr std::size_t armBegin(Side s) noexcept { return s == Side::right ? 0 : 6; }
inline constexpr std::size_t handBegin(Side s) noexcept { return s == Side::right ? 12 : 16; }
inline constexpr std::size_t kHeadBegin = 20;

/// The 22 series elastic actuators (§4.2): 12 arm joints, 8 hand joints and the neck's universal
/// joint (pitch and roll). The other head joints are stiff position-controlled motors.
inline constexpr bool isSea(Joint j) noexcept {
  const std::size_t i = index(j);
  return i < 20 || j == Joint::neck_pitch || j == Joint::neck_roll;
}
inline constexpr bool isArm(Joint j) noexcept { return index(j) < 12; }
inline constexpr bool isHand(Joint j) noexcept { return index(j) >= 12 && index(j) < 20; }
inline constexpr bool isHead(Joint j) noexcept { return index(j) >= kHeadBegin; }

inline constexpr std::string_view sideName(Side s) noexcept { return s == Side::right ? "right" : "left"; }

}  // namespace domo::body
