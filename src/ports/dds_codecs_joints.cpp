// JointState ↔ sensor_msgs/JointState and JointCommands ↔ domo_msgs/JointCommand.
#include "dds_codecs.hpp"

namespace domo::ports::dds {
namespace {

struct JointStateTraits {
  using Sample = sensor_msgs_msg_dds__JointState_;
  struct Scratch {
    std::array<char*, kMaxJoints> names{};
  };
  static bool toSample(JointState& m, std::int64_t stamp, Sample& s, Scratch& sc) noexcept {
    if (m.count > kMaxJoints) return false;
    setHeader(s.header, stamp, emptyString());
    for (std::uint32_t i = 0; i < m.count; ++i) sc.names[i] = cstr(m.name[i]);
    setSeq(s.name, sc.names.data(), m.count);
    setSeq(s.position, m.position.data(), m.count);
    setSeq(s.velocity, m.velocity.data(), m.count);
    setSeq(s.effort, m.effort.data(), m.count);
    return true;
  }
  static bool fromSample(const Sample& s, std::int64_t, JointState& m, std::int64_t* stamp) noexcept {
    // Every joint has a name and a position; velocity and effort may be empty (ROS 2 allows it).
    const std::uint32_t n = s.name._length;
    if (n > kMaxJoints || s.position._length != n || !getStamp(s.header.stamp, stamp)) return false;
    m.count = n;
    for (std::uint32_t i = 0; i < n; ++i) {
      if (!copyString(s.name._buffer[i], m.name[i])) return false;
    }
    return copySeq(s.position, n, m.position) && copySeq(s.velocity, n, m.velocity) && copySeq(s.effort, n, m.effort);
  }
};

struct JointCommandsTraits {
  using Sample = domo_msgs_msg_dds__JointCommand_;
  struct Scratch {
    std::array<char*, kMaxJoints> names{};
  };
  static bool toSample(JointCommands& m, std::int64_t stamp, Sample& s, Scratch& sc) noexcept {
    if (m.count > kMaxJoints) return false;
    setHeader(s.header, stamp, emptyString());
    for (std::uint32_t i = 0; i < m.count; ++i) sc.names[i] = cstr(m.name[i]);
    setSeq(s.name, sc.names.data(), m.count);
    setSeq(s.angle, m.angle.data(), m.count);
    setSeq(s.stiffness, m.stiffness.data(), m.count);
    setSeq(s.bias_torque, m.bias_torque.data(), m.count);
    setSeq(s.mode, m.mode.data(), m.count);
    return true;
  }
  static bool fromSample(const Sample& s, std::int64_t, JointCommands& m, std::int64_t* stamp) noexcept {
    // A command is complete or it is not applied: every array has one entry per joint.
    const std::uint32_t n = s.name._length;
    if (n > kMaxJoints || s.angle._length != n || s.stiffness._length != n || s.bias_torque._length != n ||
        s.mode._length != n || !getStamp(s.header.stamp, stamp)) {
      return false;
    }
    m.count = n;
    for (std::uint32_t i = 0; i < n; ++i) {
      if (!copyString(s.name._buffer[i], m.name[i])) return false;
      if (s.mode._buffer[i] > 1) return false;  // 0 angle, 1 zero force
    }
    return copySeq(s.angle, n, m.angle) && copySeq(s.stiffness, n, m.stiffness) &&
           copySeq(s.bias_torque, n, m.bias_torque) && copySeq(s.mode, n, m.mode);
  }
};

}  // namespace

std::unique_ptr<SampleCodec> makeJointStateCodec(const slate::PortType& type) {
  return makeTyped<JointState, JointStateTraits>(type);
}
std::unique_ptr<SampleCodec> makeJointCommandsCodec(const slate::PortType& type) {
  return makeTyped<JointCommands, JointCommandsTraits>(type);
}

}  // namespace domo::ports::dds
