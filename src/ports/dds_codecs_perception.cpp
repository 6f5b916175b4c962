// SesTargets ↔ domo_msgs/SesTargets, CameraFrameInfo ↔ domo_msgs/CameraFrame, Image ↔
// sensor_msgs/Image.
#include "dds_codecs.hpp"

namespace domo::ports::dds {
namespace {

struct SesTargetsTraits {
  using Sample = domo_msgs_msg_dds__SesTargets_;
  struct Scratch {
    std::array<domo_msgs_msg_dds__SesTarget_, kMaxSesTargets> targets{};
  };
  static bool toSample(SesTargets& m, std::int64_t stamp, Sample& s, Scratch& sc) noexcept {
    if (m.count > kMaxSesTargets) return false;
    setHeader(s.header, stamp, emptyString());
    for (std::uint32_t i = 0; i < m.count; ++i) {
      SesTarget& t = m.targets[i];
      sc.targets[i] = {t.id, cstr(t.label), t.theta, t.phi, t.r, t.weight};
    }
    setSeq(s.targets, sc.targets.data(), m.count);
    return true;
  }
  static bool fromSample(const Sample& s, std::int64_t, SesTargets& m, std::int64_t* stamp) noexcept {
    const std::uint32_t n = s.targets._length;
    if (n > kMaxSesTargets || (n > 0 && s.targets._buffer == nullptr) || !getStamp(s.header.stamp, stamp)) {
      return false;
    }
    m.count = n;
    for (std::uint32_t i = 0; i < n; ++i) {
      const domo_msgs_msg_dds__SesTarget_& t = s.targets._buffer[i];
      SesTarget& o = m.targets[i];
      if (!copyString(t.label, o.label)) return false;
      o.id = t.id;
      o.theta = t.theta;
      o.phi = t.phi;
      o.r = t.r;
      o.weight = t.weight;
    }
    return true;
  }
};

struct CameraFrameTraits {
  using Sample = domo_msgs_msg_dds__CameraFrame_;
  struct Scratch {};
  static bool toSample(CameraFrameInfo& m, std::int64_t stamp, Sample& s, Scratch&) noexcept {
    setHeader(s.header, stamp, cstr(m.frame_id));
    s.index = m.index;
    s.eye = m.eye;
    s.width = m.width;
    s.height = m.height;
    s.fx = m.fx;
    s.fy = m.fy;
    s.cx = m.cx;
    s.cy = m.cy;
    s.camera_pose.position = {m.position[0], m.position[1], m.position[2]};
    s.camera_pose.orientation = {m.orientation[0], m.orientation[1], m.orientation[2], m.orientation[3]};
    return true;
  }
  static bool fromSample(const Sample& s, std::int64_t, CameraFrameInfo& m, std::int64_t* stamp) noexcept {
    if (s.eye > 1 || !getStamp(s.header.stamp, stamp) || !copyString(s.header.frame_id, m.frame_id)) return false;
    m.index = s.index;
    m.eye = s.eye;
    m.width = s.width;
    m.height = s.height;
    m.fx = s.fx;
    m.fy = s.fy;
    m.cx = s.cx;
    m.cy = s.cy;
    m.position = {s.camera_pose.position.x, s.camera_pose.position.y, s.camera_pose.position.z};
    m.orientation = {s.camera_pose.orientation.x, s.camera_pose.orientation.y, s.camera_pose.orientation.z,
                     s.camera_pose.orientation.w};
    return true;
  }
};

struct ImageTraits {
  using Sample = sensor_msgs_msg_dds__Image_;
  struct Scratch {};
  static bool toSample(Image& m, std::int64_t stamp, Sample& s, Scratch&) noexcept {
    const std::uint64_t bytes = static_cast<std::uint64_t>(m.step) * m.height;
    if (bytes > kMaxImageBytes) return false;
    setHeader(s.header, stamp, cstr(m.frame_id));
    s.height = m.height;
    s.width = m.width;
    s.encoding = cstr(m.encoding);
    s.is_bigendian = m.is_bigendian;
    s.step = m.step;
    setSeq(s.data, m.data.data(), static_cast<std::uint32_t>(bytes));
    return true;
  }
  static bool fromSample(const Sample& s, std::int64_t, Image& m, std::int64_t* stamp) noexcept {
    const std::uint64_t bytes = static_cast<std::uint64_t>(s.step) * s.height;
    if (bytes > kMaxImageBytes || s.data._length != bytes || (bytes > 0 && s.data._buffer == nullptr) ||
        !getStamp(s.header.stamp, stamp) || !copyString(s.header.frame_id, m.frame_id) ||
        !copyString(s.encoding, m.encoding)) {
      return false;
    }
    m.height = s.height;
    m.width = s.width;
    m.step = s.step;
    m.is_bigendian = s.is_bigendian;
    if (bytes > 0) std::memcpy(m.data.data(), s.data._buffer, bytes);
    return true;
  }
};

}  // namespace

std::unique_ptr<SampleCodec> makeSesTargetsCodec(const slate::PortType& type) {
  return makeTyped<SesTargets, SesTargetsTraits>(type);
}
std::unique_ptr<SampleCodec> makeCameraFrameCodec(const slate::PortType& type) {
  return makeTyped<CameraFrameInfo, CameraFrameTraits>(type);
}
std::unique_ptr<SampleCodec> makeImageCodec(const slate::PortType& type) { return makeTyped<Image, ImageTraits>(type); }

}  // namespace domo::ports::dds
