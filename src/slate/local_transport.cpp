#include "domo/slate/local_transport.hpp"

#include <cstring>

#include "domo/slate/common.hpp"

namespace domo::slate {

// One subscriber's single-producer single-consumer queue. Slot layout: [stamp (8 bytes)][message].
struct LocalTransport::Queue {
  Queue(std::size_t message_size, std::size_t depth)
      : message_size(message_size),
        slot_size(8 + ((message_size + 7) / 8) * 8),
        depth(depth),
        data(slot_size * depth) {}

  bool push(const std::byte* message, std::int64_t stamp) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    if (head - tail >= depth) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    std::byte* slot = data.data() + (head % depth) * slot_size;
    std::memcpy(slot, &stamp, 8);
    std::memcpy(slot + 8, message, message_size);
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  bool pop(std::byte* message, std::int64_t* stamp) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    if (tail == head) return false;
    const std::byte* slot = data.data() + (tail % depth) * slot_size;
    if (stamp) std::memcpy(stamp, slot, 8);
    std::memcpy(message, slot + 8, message_size);
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  std::size_t size() const noexcept {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire));
  }

  const std::size_t message_size;
  const std::size_t slot_size;
  const std::size_t depth;
  std::vector<std::byte> data;
  std::atomic<std::uint64_t> head_{0};
  std::atomic<std::uint64_t> tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

struct LocalTransport::Topic {
  std::string name;
  PortType type;
  bool has_writer = false;
  std::atomic<std::uint64_t> sent{0};
  std::vector<std::unique_ptr<Queue>> queues;  // fixed once messages flow
};

namespace {

class LocalWriter final : public PortWriterChannel {
 public:
  explicit LocalWriter(LocalTransport::Topic& t) : topic_(t) {}
  bool write(const std::byte* message, std::int64_t stamp_ns) noexcept override;

 private:
  LocalTransport::Topic& topic_;
};

class LocalReader final : public PortReaderChannel {
 public:
  explicit LocalReader(LocalTransport::Queue& q) : queue_(q) {}
  bool read(std::byte* message, std::int64_t* stamp_ns) noexcept override { return queue_.pop(message, stamp_ns); }
  std::size_t available() const noexcept override { return queue_.size(); }
  std::uint64_t dropped() const noexcept override { return queue_.dropped_.load(std::memory_order_relaxed); }

 private:
  LocalTransport::Queue& queue_;
};

}  // namespace

bool LocalWriter::write(const std::byte* message, std::int64_t stamp_ns) noexcept {
  topic_.sent.fetch_add(1, std::memory_order_relaxed);
  bool all = true;
  for (auto& q : topic_.queues) all &= q->push(message, stamp_ns);
  return all;
}

LocalTransport::LocalTransport() = default;
LocalTransport::~LocalTransport() = default;

LocalTransport::Topic& LocalTransport::topicFor(const std::string& topic, const PortType& type) {
  if (topic.empty()) throw DeclarationError("a port topic needs a name");
  auto it = topics_.find(topic);
  if (it == topics_.end()) {
    auto t = std::make_unique<Topic>();
    t->name = topic;
    t->type = type;
    it = topics_.emplace(topic, std::move(t)).first;
  } else if (!(it->second->type == type)) {
    throw DeclarationError("port topic '" + topic + "' carries " + it->second->type.name + " (" +
                           std::to_string(it->second->type.size) + " bytes), not " + type.name + " (" +
                           std::to_string(type.size) + " bytes)");
  }
  return *it->second;
}

std::unique_ptr<PortWriterChannel> LocalTransport::advertise(const std::string& topic, const PortType& type) {
  std::lock_guard<std::mutex> lock(mutex_);
  Topic& t = topicFor(topic, type);
  if (t.has_writer) throw DeclarationError("port topic '" + topic + "' already has a publisher");
  t.has_writer = true;
  return std::make_unique<LocalWriter>(t);
}

std::unique_ptr<PortReaderChannel> LocalTransport::subscribe(const std::string& topic, const PortType& type,
                                                             std::size_t depth) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (depth == 0) throw DeclarationError("port topic '" + topic + "': queue depth must be at least 1");
  Topic& t = topicFor(topic, type);
  if (t.sent.load() > 0) {
    throw DeclarationError("port topic '" + topic + "': subscribe before the first message is sent");
  }
  t.queues.push_back(std::make_unique<Queue>(type.size, depth));
  return std::make_unique<LocalReader>(*t.queues.back());
}

std::vector<std::string> LocalTransport::topics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [name, t] : topics_) out.push_back(name);
  return out;
}

}  // namespace domo::slate
