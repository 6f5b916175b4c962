#pragma once
// Private to domo_ports: conversion between the port messages of messages.hpp (as the bytes their
// PortCodec makes) and the C samples idlc generates from src/ports/idl/*.idl, and the table that
// says which DDS type and default QoS each port type gets. Includes Cyclone DDS.
#include <dds/dds.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include "domo/ports/messages.hpp"
#include "domo/ports/qos.hpp"
#include "domo/slate/port.hpp"
#include "domo_msgs.h"
#include "sensor_msgs.h"
#include "std_msgs.h"

namespace domo::ports::dds {

/// Converts one port type; one instance per channel (it owns the sample it fills).
class SampleCodec {
 public:
  virtual ~SampleCodec() = default;
  /// Fill the codec's sample from an encoded port message and its stamp. nullptr if the message
  /// cannot be sent (e.g. a joint count above kMaxJoints). The sample stays valid until the next call.
  virtual const void* encode(const std::byte* message, std::int64_t stamp_ns) noexcept = 0;
  /// Decode a received sample into an encoded port message and its stamp; false if it is malformed
  /// or does not fit. source_ns is the sender's write time (used by types without a header).
  virtual bool decode(const void* sample, std::int64_t source_ns, std::byte* message,
                      std::int64_t* stamp_ns) noexcept = 0;
};

struct Binding {
  std::string_view port_type;  // the PortCodec type name; empty for the blob binding
  std::size_t size;            // sizeof the message (0 for the blob: any)
  const dds_topic_descriptor_t* descriptor;
  PortQos qos;  // the default QoS (docs/ports.md)
  std::unique_ptr<SampleCodec> (*make)(const slate::PortType& type);
};

/// The binding of a port type: the typed one when the name and size match a message of
/// messages.hpp, the blob binding otherwise.
const Binding& bindingFor(const slate::PortType& type) noexcept;

// --- helpers shared by the codecs ---------------------------------------------------------------

inline constexpr std::int64_t kNsPerS = 1000000000;

inline void setStamp(builtin_interfaces_msg_dds__Time_& t, std::int64_t ns) noexcept {
  std::int64_t sec = ns / kNsPerS;
  std::int64_t rem = ns % kNsPerS;
  if (rem < 0) {
    rem += kNsPerS;
    --sec;
  }
  t.sec = static_cast<std::int32_t>(sec);
  t.nanosec = static_cast<std::uint32_t>(rem);
}
inline bool getStamp(const builtin_interfaces_msg_dds__Time_& t, std::int64_t* ns) noexcept {
  if (t.nanosec >= static_cast<std::uint32_t>(kNsPerS)) return false;
  *ns = static_cast<std::int64_t>(t.sec) * kNsPerS + static_cast<std::int64_t>(t.nanosec);
  return true;
}
inline char* emptyString() noexcept {
  static char empty[1] = {'\0'};
  return empty;
}
/// The text's characters, NUL-terminated (the last character is forced to NUL).
template <std::size_t N>
char* cstr(Text<N>& t) noexcept {
  t.chars[N - 1] = '\0';
  return t.chars.data();
}
inline void setHeader(std_msgs_msg_dds__Header_& h, std::int64_t stamp_ns, char* frame_id) noexcept {
  setStamp(h.stamp, stamp_ns);
  h.frame_id = frame_id;
}
template <typename Seq, typename T>
void setSeq(Seq& s, T* buffer, std::uint32_t n) noexcept {
  s._maximum = n;
  s._length = n;
  s._buffer = buffer;
  s._release = false;
}
/// Copy a received string; false if it does not fit (NULL is the empty string).
template <std::size_t N>
bool copyString(const char* s, Text<N>& out) noexcept {
  if (s == nullptr) {
    out.chars[0] = '\0';
    return true;
  }
  const void* end = std::memchr(s, '\0', N);
  if (end == nullptr) return false;
  std::memcpy(out.chars.data(), s, static_cast<std::size_t>(static_cast<const char*>(end) - s) + 1);
  return true;
}
/// Copy a received sequence of n or 0 values (0: zeros); false for any other length.
template <typename Seq, typename T, std::size_t M>
bool copySeq(const Seq& s, std::uint32_t n, std::array<T, M>& out) noexcept {
  if (s._length == 0) return true;
  if (s._length != n || s._buffer == nullptr) return false;
  std::copy(s._buffer, s._buffer + n, out.begin());
  return true;
}

/// A codec from a traits class: Traits::Sample, Traits::Scratch, toSample(msg, stamp, sample,
/// scratch) → bool, fromSample(sample, source_ns, msg, stamp) → bool.
template <typename Msg, typename Traits>
class TypedCodec final : public SampleCodec {
 public:
  const void* encode(const std::byte* message, std::int64_t stamp_ns) noexcept override {
    std::memcpy(&msg_, message, sizeof(Msg));
    return Traits::toSample(msg_, stamp_ns, sample_, scratch_) ? &sample_ : nullptr;
  }
  bool decode(const void* sample, std::int64_t source_ns, std::byte* message,
              std::int64_t* stamp_ns) noexcept override {
    std::memcpy(&out_, &blank_, sizeof(Msg));
    if (!Traits::fromSample(*static_cast<const typename Traits::Sample*>(sample), source_ns, out_, stamp_ns)) {
      return false;
    }
    std::memcpy(message, &out_, sizeof(Msg));
    return true;
  }

 private:
  Msg msg_{};
  Msg out_{};
  const Msg blank_{};
  typename Traits::Sample sample_{};
  typename Traits::Scratch scratch_{};
};

template <typename Msg, typename Traits>
std::unique_ptr<SampleCodec> makeTyped(const slate::PortType&) {
  return std::make_unique<TypedCodec<Msg, Traits>>();
}

// The codecs, by group (dds_codecs_*.cpp).
std::unique_ptr<SampleCodec> makeJointStateCodec(const slate::PortType& type);
std::unique_ptr<SampleCodec> makeJointCommandsCodec(const slate::PortType& type);
std::unique_ptr<SampleCodec> makeSesTargetsCodec(const slate::PortType& type);
std::unique_ptr<SampleCodec> makeCameraFrameCodec(const slate::PortType& type);
std::unique_ptr<SampleCodec> makeImageCodec(const slate::PortType& type);
std::unique_ptr<SampleCodec> makeSkillStatusCodec(const slate::PortType& type);
std::unique_ptr<SampleCodec> makeTraceLineCodec(const slate::PortType& type);
std::unique_ptr<SampleCodec> makeSpeechCommandCodec(const slate::PortType& type);
std::unique_ptr<SampleCodec> makeBlobCodec(const slate::PortType& type);

}  // namespace domo::ports::dds
