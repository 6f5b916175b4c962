// SkillStatus ↔ domo_msgs/SkillStatus, TraceLine ↔ std_msgs/String, SpeechCommand ↔
// domo_msgs/SpeechCommand, and any other port type ↔ domo_msgs/Blob.
#include <vector>

#include "dds_codecs.hpp"

namespace domo::ports::dds {
namespace {

struct SkillStatusTraits {
  using Sample = domo_msgs_msg_dds__SkillStatus_;
  struct Scratch {};
  static bool toSample(SkillStatus& m, std::int64_t stamp, Sample& s, Scratch&) noexcept {
    setHeader(s.header, stamp, emptyString());
    s.skill = cstr(m.skill);
    s.stage = cstr(m.stage);
    s.stage_index = m.stage_index;
    s.active = m.active;
    s.outcome = m.outcome;
    return true;
  }
  static bool fromSample(const Sample& s, std::int64_t, SkillStatus& m, std::int64_t* stamp) noexcept {
    if (s.outcome > 2 || !getStamp(s.header.stamp, stamp)) return false;
    if (!copyString(s.skill, m.skill) || !copyString(s.stage, m.stage)) return false;
    m.stage_index = s.stage_index;
    m.active = s.active;
    m.outcome = s.outcome;
    return true;
  }
};

struct TraceLineTraits {
  using Sample = std_msgs_msg_dds__String_;
  struct Scratch {};
  static bool toSample(TraceLine& m, std::int64_t, Sample& s, Scratch&) noexcept {
    s.data = cstr(m.text);
    return true;
  }
  static bool fromSample(const Sample& s, std::int64_t source_ns, TraceLine& m, std::int64_t* stamp) noexcept {
    *stamp = source_ns;  // std_msgs/String has no header
    return copyString(s.data, m.text);
  }
};

struct SpeechCommandTraits {
  using Sample = domo_msgs_msg_dds__SpeechCommand_;
  struct Scratch {};
  static bool toSample(SpeechCommand& m, std::int64_t stamp, Sample& s, Scratch&) noexcept {
    setHeader(s.header, stamp, emptyString());
    s.command = cstr(m.command);
    s.text = cstr(m.text);
    s.confidence = m.confidence;
    return true;
  }
  static bool fromSample(const Sample& s, std::int64_t, SpeechCommand& m, std::int64_t* stamp) noexcept {
    if (!getStamp(s.header.stamp, stamp)) return false;
    m.confidence = s.confidence;
    return copyString(s.command, m.command) && copyString(s.text, m.text);
  }
};

// Any other fixed-size port type: the type name and the exact size are checked on receipt.
class BlobCodec final : public SampleCodec {
 public:
  explicit BlobCodec(const slate::PortType& type) : type_name_(type.name), size_(type.size), bytes_(type.size) {
    sample_.type_name = type_name_.data();
    setSeq(sample_.data, reinterpret_cast<std::uint8_t*>(bytes_.data()), static_cast<std::uint32_t>(size_));
  }
  const void* encode(const std::byte* message, std::int64_t stamp_ns) noexcept override {
    if (size_ > 0) std::memcpy(bytes_.data(), message, size_);
    setHeader(sample_.header, stamp_ns, emptyString());
    return &sample_;
  }
  bool decode(const void* sample, std::int64_t, std::byte* message, std::int64_t* stamp_ns) noexcept override {
    const auto& s = *static_cast<const domo_msgs_msg_dds__Blob_*>(sample);
    if (s.type_name == nullptr || type_name_ != s.type_name) return false;  // another type on this topic
    if (s.data._length != size_ || (size_ > 0 && s.data._buffer == nullptr)) return false;
    if (!getStamp(s.header.stamp, stamp_ns)) return false;
    if (size_ > 0) std::memcpy(message, s.data._buffer, size_);
    return true;
  }

 private:
  std::string type_name_;
  std::size_t size_;
  std::vector<std::byte> bytes_;
  domo_msgs_msg_dds__Blob_ sample_{};
};

}  // namespace

std::unique_ptr<SampleCodec> makeSkillStatusCodec(const slate::PortType& type) {
  return makeTyped<SkillStatus, SkillStatusTraits>(type);
}
std::unique_ptr<SampleCodec> makeTraceLineCodec(const slate::PortType& type) {
  return makeTyped<TraceLine, TraceLineTraits>(type);
}
std::unique_ptr<SampleCodec> makeSpeechCommandCodec(const slate::PortType& type) {
  return makeTyped<SpeechCommand, SpeechCommandTraits>(type);
}
std::unique_ptr<SampleCodec> makeBlobCodec(const slate::PortType& type) { return std::make_unique<BlobCodec>(type); }

}  // namespace domo::ports::dds
