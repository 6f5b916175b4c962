#pragma once
// Port: typed message passing between Slate processes (thesis §5.2.1: "A port allows Yarp based
// TCP/IP interprocess communication between Slate modules. Connections between modules are formed
// through a static naming scheme"). The interface is transport-neutral: an OutPort<T> publishes on a
// named topic, every InPort<T> subscribed to that topic receives the messages in order, and a
// Transport moves encoded bytes. LocalTransport (local_transport.hpp) connects processes in one
// program; ports::DdsTransport (domo/ports/dds_transport.hpp) carries them across processes and
// machines over DDS.
//
// Messages are fixed-size: PortCodec<T> encodes T into sizeof-like fixed bytes. The default codec
// copies trivially copyable types; specialise PortCodec<T> for other types (e.g. Eigen matrices).
// send() and receive() never allocate or block: a full subscriber queue drops the new message and
// counts it.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

namespace domo::slate {

/// The identity of a message type on a topic: a name and the encoded size. Publishers and
/// subscribers of one topic must agree on both.
struct PortType {
  std::string name;
  std::size_t size = 0;
  bool operator==(const PortType& o) const { return name == o.name && size == o.size; }
};

/// Fixed-size encoding of a message type. The default handles trivially copyable types.
template <typename T>
struct PortCodec {
  static_assert(std::is_trivially_copyable_v<T>,
                "slate::PortCodec<T>: T is not trivially copyable; specialise domo::slate::PortCodec<T> "
                "with kSize, type(), encode() and decode()");
  static constexpr std::size_t kSize = sizeof(T);
  static PortType type() { return PortType{typeid(T).name(), sizeof(T)}; }
  static void encode(const T& msg, std::byte* out) noexcept { std::memcpy(out, &msg, sizeof(T)); }
  static void decode(const std::byte* in, T& msg) noexcept { std::memcpy(&msg, in, sizeof(T)); }
};

/// The sending end of a topic on some transport.
class PortWriterChannel {
 public:
  virtual ~PortWriterChannel() = default;
  /// Deliver one encoded message with its stamp (ns on the sender's clock) to every subscriber.
  /// Returns false if some subscriber's queue was full (the message was dropped for it).
  virtual bool write(const std::byte* message, std::int64_t stamp_ns) noexcept = 0;
};

/// What a subscriber knows of its topic's publishers. A transport that cannot tell (LocalTransport)
/// reports `alive` and zero counts.
struct PortLink {
  bool alive = true;                  // a publisher is there and its messages arrive within the deadline
  std::int32_t publishers = -1;       // matched publishers (-1: unknown)
  std::uint64_t deadline_missed = 0;  // deadline periods that passed without a message
  std::uint64_t stale = 0;            // messages discarded as older than the port's maximum age
  std::uint64_t rejected = 0;         // messages discarded as malformed, oversized or of another type
};

/// The receiving end of a topic on some transport (one subscriber).
class PortReaderChannel {
 public:
  virtual ~PortReaderChannel() = default;
  /// Take the oldest message; false if none is waiting.
  virtual bool read(std::byte* message, std::int64_t* stamp_ns) noexcept = 0;
  /// Messages waiting.
  virtual std::size_t available() const noexcept = 0;
  /// Messages dropped because this subscriber's queue was full.
  virtual std::uint64_t dropped() const noexcept = 0;
  /// The publishers' liveliness and the messages discarded on the way (network transports).
  virtual PortLink link() const noexcept { return {}; }
};

/// Moves messages between ports. Opening channels happens at setup time and may allocate or throw
/// (bad topic, type mismatch); the channels' read and write never do.
class Transport {
 public:
  virtual ~Transport() = default;
  virtual std::unique_ptr<PortWriterChannel> advertise(const std::string& topic, const PortType& type) = 0;
  virtual std::unique_ptr<PortReaderChannel> subscribe(const std::string& topic, const PortType& type,
                                                       std::size_t depth) = 0;
};

/// The type-independent part of a port (what the process and inspection see).
class PortBase {
 public:
  virtual ~PortBase() = default;
  const std::string& topic() const noexcept { return topic_; }
  virtual bool isOutput() const noexcept = 0;
  std::uint64_t messages() const noexcept { return messages_; }
  std::uint64_t drops() const noexcept { return drops_; }

 protected:
  explicit PortBase(std::string topic) : topic_(std::move(topic)) {}
  std::string topic_;
  std::uint64_t messages_ = 0;  // sent or received
  std::uint64_t drops_ = 0;     // messages that did not reach a subscriber
};

template <typename T, typename Codec = PortCodec<T>>
class OutPort final : public PortBase {
 public:
  OutPort(Transport& transport, std::string topic)
      : PortBase(std::move(topic)), channel_(transport.advertise(topic_, Codec::type())), buffer_(Codec::kSize) {}

  /// Publish msg stamped with stamp_ns. False if a subscriber dropped it.
  bool send(const T& msg, std::int64_t stamp_ns) noexcept {
    Codec::encode(msg, buffer_.data());
    ++messages_;
    const bool ok = channel_->write(buffer_.data(), stamp_ns);
    if (!ok) ++drops_;
    return ok;
  }
  bool isOutput() const noexcept override { return true; }

 private:
  std::unique_ptr<PortWriterChannel> channel_;
  std::vector<std::byte> buffer_;
};

template <typename T, typename Codec = PortCodec<T>>
class InPort final : public PortBase {
 public:
  InPort(Transport& transport, std::string topic, std::size_t depth = 16)
      : PortBase(std::move(topic)),
        channel_(transport.subscribe(topic_, Codec::type(), depth)),
        buffer_(Codec::kSize) {}

  /// Take the oldest waiting message. False if none.
  bool receive(T& msg) noexcept {
    std::int64_t stamp = 0;
    if (!channel_->read(buffer_.data(), &stamp)) return false;
    Codec::decode(buffer_.data(), msg);
    last_stamp_ns_ = stamp;
    ++messages_;
    return true;
  }
  /// Take every waiting message and keep the newest. False if none was waiting.
  bool latest(T& msg) noexcept {
    bool any = false;
    while (receive(msg)) any = true;
    return any;
  }
  std::size_t available() const noexcept { return channel_->available(); }
  /// Stamp of the last message received (ns on the sender's clock; -1 before the first).
  std::int64_t lastStampNs() const noexcept { return last_stamp_ns_; }
  std::uint64_t dropped() const noexcept { return channel_->dropped(); }
  /// Whether the publisher is alive and what was discarded (stale, malformed); see PortLink.
  PortLink link() const noexcept { return channel_->link(); }
  bool isOutput() const noexcept override { return false; }

 private:
  std::unique_ptr<PortReaderChannel> channel_;
  std::vector<std::byte> buffer_;
  std::int64_t last_stamp_ns_ = -1;
};

}  // namespace domo::slate
