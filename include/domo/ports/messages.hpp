#pragma once
// The messages libdomo's processes exchange through Slate ports (docs/ports.md). Each is a fixed-size,
// trivially copyable struct, so it crosses a LocalTransport by a copy and the DDS transport without
// allocating in our layer; each has a stable port type name (its PortCodec below), which the DDS
// transport maps to a ROS 2 message (sensor_msgs/JointState, sensor_msgs/Image, std_msgs/String) or
// to one of libdomo's own (domo_msgs/...). The port stamp (OutPort::send) travels as the message
// header's stamp. This header does not include Cyclone DDS.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <type_traits>

#include "domo/slate/port.hpp"

namespace domo::ports {

/// A NUL-terminated string of at most N - 1 characters.
template <std::size_t N>
struct Text {
  static constexpr std::size_t kCapacity = N;
  std::array<char, N> chars{};

  /// Set the text; false (and unchanged) if it does not fit.
  bool set(std::string_view s) noexcept {
    if (s.size() >= N) return false;
    std::memcpy(chars.data(), s.data(), s.size());
    chars[s.size()] = '\0';
    return true;
  }
  std::string_view view() const noexcept {
    return std::string_view(chars.data(),
                            static_cast<std::size_t>(std::find(chars.begin(), chars.end(), '\0') - chars.begin()));
  }
  const char* c_str() const noexcept { return chars.data(); }
  bool operator==(const Text& o) const noexcept { return view() == o.view(); }
};

inline constexpr std::size_t kMaxJoints = 32;        // Domo has 29 (body::kJointCount)
inline constexpr std::size_t kJointNameLength = 32;  // including the NUL
using JointName = Text<kJointNameLength>;
using FrameId = Text<32>;

/// Robot state → sensor_msgs/JointState: per joint the angle (position, rad), velocity (rad/s) and
/// SEA torque (effort, N m), named. A received message with empty velocity or effort arrays (allowed
/// by ROS 2) gives zeros for them.
struct JointState {
  std::uint32_t count = 0;  // joints in use, ≤ kMaxJoints
  std::array<JointName, kMaxJoints> name{};
  std::array<double, kMaxJoints> position{};
  std::array<double, kMaxJoints> velocity{};
  std::array<double, kMaxJoints> effort{};
};

/// Joint commands → domo_msgs/JointCommand: per joint the desired angle (rad), the stiffness Kps ∈
/// [0, 1], the bias torque (N m) and the mode (0 angle, 1 zero force) of Eq. 4.4.
struct JointCommands {
  std::uint32_t count = 0;
  std::array<JointName, kMaxJoints> name{};
  std::array<double, kMaxJoints> angle{};
  std::array<double, kMaxJoints> stiffness{};
  std::array<double, kMaxJoints> bias_torque{};
  std::array<std::uint8_t, kMaxJoints> mode{};
};

/// Sensory EgoSphere targets and features → domo_msgs/SesTargets: [θ, φ, r] in {S} (thesis §6.3).
struct SesTarget {
  std::uint32_t id = 0;
  Text<32> label{};
  double theta = 0.0;   // rad
  double phi = 0.0;     // rad
  double r = 0.0;       // m
  double weight = 0.0;  // salience or probability
};
inline constexpr std::size_t kMaxSesTargets = 32;
struct SesTargets {
  std::uint32_t count = 0;
  std::array<SesTarget, kMaxSesTargets> targets{};
};

/// Camera frame metadata → domo_msgs/CameraFrame: the frame number, the eye, the intrinsics and the
/// camera pose T_W_C at capture (position in m, orientation as a unit quaternion x, y, z, w).
struct CameraFrameInfo {
  std::int64_t index = -1;
  std::uint8_t eye = 0;  // 0 right, 1 left
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // px
  std::array<double, 3> position{};
  std::array<double, 4> orientation{0.0, 0.0, 0.0, 1.0};
  FrameId frame_id{};
};

/// An image → sensor_msgs/Image, at most kMaxImageBytes of pixels (320 x 240 BGR, the size of
/// Domo's frames, §5.1). data[0, step * height) is used.
inline constexpr std::size_t kMaxImageBytes = 320 * 240 * 3;
struct Image {
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  std::uint32_t step = 0;  // bytes per row
  std::uint8_t is_bigendian = 0;
  Text<16> encoding{};  // "bgr8", "mono8", ...
  FrameId frame_id{};
  std::array<std::uint8_t, kMaxImageBytes> data{};
};

/// The stage of a manual skill → domo_msgs/SkillStatus (thesis Fig. 5-5).
struct SkillStatus {
  Text<32> skill{};
  Text<16> stage{};  // "Wait", "Ready", ..., "Success", "Failure"
  std::uint8_t stage_index = 0;
  bool active = false;
  std::uint8_t outcome = 0;  // 0 running, 1 succeeded, 2 failed
};

/// One line of the Slate trace (JSON, docs/slate.md) → std_msgs/String. std_msgs/String has no
/// header: across DDS the stamp is the sender's write time (ns since the Unix epoch).
struct TraceLine {
  Text<512> text{};
};

/// A recognised vocal request → domo_msgs/SpeechCommand (thesis §8.1.4).
struct SpeechCommand {
  Text<24> command{};  // speech::name(Command): "take", "give", ...
  Text<128> text{};    // what was heard
  float confidence = 0.0f;
};

}  // namespace domo::ports

namespace domo::slate {

namespace detail {
/// A copy codec with a stable type name (the DDS transport chooses its ROS 2 type by it).
template <typename T>
struct NamedCopyCodec {
  static_assert(std::is_trivially_copyable_v<T>);
  static constexpr std::size_t kSize = sizeof(T);
  static void encode(const T& msg, std::byte* out) noexcept { std::memcpy(out, &msg, sizeof(T)); }
  static void decode(const std::byte* in, T& msg) noexcept { std::memcpy(&msg, in, sizeof(T)); }
};
}  // namespace detail

#define DOMO_PORTS_NAMED_CODEC(T, NAME)                          \
  template <>                                                    \
  struct PortCodec<T> : detail::NamedCopyCodec<T> {              \
    static PortType type() { return PortType{NAME, sizeof(T)}; } \
  }
DOMO_PORTS_NAMED_CODEC(ports::JointState, "domo_ports/JointState");
DOMO_PORTS_NAMED_CODEC(ports::JointCommands, "domo_ports/JointCommands");
DOMO_PORTS_NAMED_CODEC(ports::SesTargets, "domo_ports/SesTargets");
DOMO_PORTS_NAMED_CODEC(ports::CameraFrameInfo, "domo_ports/CameraFrameInfo");
DOMO_PORTS_NAMED_CODEC(ports::Image, "domo_ports/Image");
DOMO_PORTS_NAMED_CODEC(ports::SkillStatus, "domo_ports/SkillStatus");
DOMO_PORTS_NAMED_CODEC(ports::TraceLine, "domo_ports/TraceLine");
DOMO_PORTS_NAMED_CODEC(ports::SpeechCommand, "domo_ports/SpeechCommand");
#undef DOMO_PORTS_NAMED_CODEC

}  // namespace domo::slate
