// DdsTransport: Slate port channels over Cyclone DDS (docs/ports.md).
#include "domo/ports/dds_transport.hpp"

#include <atomic>
#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "dds_codecs.hpp"
#include "domo/slate/common.hpp"

namespace domo::ports {
namespace {

using slate::DeclarationError;

std::string ddsError(const char* what, dds_return_t rc) {
  return std::string("DdsTransport: ") + what + " failed: " + dds_strretcode(rc);
}

// A domain may be created once per process: transports on the same domain id share it.
struct DomainRegistry {
  std::mutex mutex;
  std::map<std::uint32_t, std::pair<dds_entity_t, int>> domains;  // id -> (handle, users)

  static DomainRegistry& get() {
    static DomainRegistry r;
    return r;
  }
  void acquire(std::uint32_t id, const std::string& config) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = domains.find(id);
    if (it != domains.end()) {
      ++it->second.second;
      return;
    }
    const dds_entity_t d = dds_create_domain(id, config.c_str());
    if (d < 0) throw std::runtime_error(ddsError("dds_create_domain", d) + " (domain " + std::to_string(id) + ")");
    domains.emplace(id, std::make_pair(d, 1));
  }
  void release(std::uint32_t id) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = domains.find(id);
    if (it == domains.end()) return;
    if (--it->second.second == 0) {
      dds_delete(it->second.first);
      domains.erase(it);
    }
  }
};

dds_qos_t* makeQos(const PortQos& q, std::size_t reader_depth) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos,
                       q.reliability == Reliability::reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  const std::size_t depth = reader_depth > 0 ? reader_depth : q.history_depth;
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, static_cast<int32_t>(depth));
  dds_qset_durability(qos, q.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  if (q.deadline_ns > 0) dds_qset_deadline(qos, q.deadline_ns);
  dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, q.liveliness_lease_ns > 0 ? q.liveliness_lease_ns : DDS_INFINITY);
  return qos;
}

class DdsWriter final : public slate::PortWriterChannel {
 public:
  DdsWriter(dds_entity_t writer, std::unique_ptr<dds::SampleCodec> codec) : writer_(writer), codec_(std::move(codec)) {}
  ~DdsWriter() override { dds_delete(writer_); }
  bool write(const std::byte* message, std::int64_t stamp_ns) noexcept override {
    const void* sample = codec_->encode(message, stamp_ns);
    return sample != nullptr && dds_write(writer_, sample) == DDS_RETCODE_OK;
  }

 private:
  dds_entity_t writer_;
  std::unique_ptr<dds::SampleCodec> codec_;
};

class DdsReader final : public slate::PortReaderChannel {
 public:
  DdsReader(dds_entity_t reader, std::unique_ptr<dds::SampleCodec> codec, const PortQos& qos, std::size_t depth)
      : reader_(reader), codec_(std::move(codec)), qos_(qos), loans_(depth, nullptr), infos_(depth) {
    dds_set_status_mask(reader_, DDS_DATA_AVAILABLE_STATUS | DDS_LIVELINESS_CHANGED_STATUS |
                                     DDS_REQUESTED_DEADLINE_MISSED_STATUS | DDS_SUBSCRIPTION_MATCHED_STATUS |
                                     DDS_SAMPLE_LOST_STATUS | DDS_SAMPLE_REJECTED_STATUS);
  }
  ~DdsReader() override { dds_delete(reader_); }

  bool read(std::byte* message, std::int64_t* stamp_ns) noexcept override {
    std::int64_t stamp = 0;
    for (;;) {
      void* buf[1] = {nullptr};
      dds_sample_info_t info;
      const dds_return_t n = dds_take(reader_, buf, &info, 1, 1);
      if (n <= 0) return false;
      bool ok = false;
      if (info.valid_data) {  // else a dispose or unregister notice
        if (qos_.max_age_ns > 0 && dds_time() - info.source_timestamp > qos_.max_age_ns) {
          stale_.fetch_add(1, std::memory_order_relaxed);
        } else if (codec_->decode(buf[0], info.source_timestamp, message, &stamp)) {
          ok = true;
        } else {
          rejected_.fetch_add(1, std::memory_order_relaxed);
        }
      }
      dds_return_loan(reader_, buf, n);
      if (ok) {
        if (stamp_ns != nullptr) *stamp_ns = stamp;
        dds_requested_deadline_missed_status_t dl;
        if (qos_.deadline_ns > 0 && dds_get_requested_deadline_missed_status(reader_, &dl) == DDS_RETCODE_OK) {
          missed_at_read_.store(dl.total_count, std::memory_order_relaxed);
        }
        received_.store(true, std::memory_order_relaxed);
        return true;
      }
    }
  }

  std::size_t available() const noexcept override {
    std::fill(loans_.begin(), loans_.end(), nullptr);
    const auto max = static_cast<uint32_t>(loans_.size());
    const dds_return_t n = dds_read(reader_, loans_.data(), infos_.data(), max, max);
    if (n <= 0) return 0;
    std::size_t valid = 0;
    for (dds_return_t i = 0; i < n; ++i) valid += infos_[static_cast<std::size_t>(i)].valid_data ? 1 : 0;
    dds_return_loan(reader_, loans_.data(), n);
    return valid;
  }

  std::uint64_t dropped() const noexcept override {
    std::uint64_t total = 0;
    dds_sample_lost_status_t lost;
    if (dds_get_sample_lost_status(reader_, &lost) == DDS_RETCODE_OK) total += lost.total_count;
    dds_sample_rejected_status_t rej;
    if (dds_get_sample_rejected_status(reader_, &rej) == DDS_RETCODE_OK) total += rej.total_count;
    return total;
  }

  slate::PortLink link() const noexcept override {
    slate::PortLink l;
    dds_subscription_matched_status_t sm{};
    dds_liveliness_changed_status_t lv{};
    dds_requested_deadline_missed_status_t dl{};
    dds_get_subscription_matched_status(reader_, &sm);
    dds_get_liveliness_changed_status(reader_, &lv);
    dds_get_requested_deadline_missed_status(reader_, &dl);
    l.publishers = static_cast<std::int32_t>(sm.current_count);
    l.deadline_missed = dl.total_count;
    l.stale = stale_.load(std::memory_order_relaxed);
    l.rejected = rejected_.load(std::memory_order_relaxed);
    l.alive = sm.current_count > 0 && lv.alive_count > 0;
    if (qos_.deadline_ns > 0) {
      // Alive once a message was read and no deadline has passed without one since.
      l.alive = l.alive && received_.load(std::memory_order_relaxed) &&
                dl.total_count == missed_at_read_.load(std::memory_order_relaxed);
    }
    return l;
  }

 private:
  dds_entity_t reader_;
  std::unique_ptr<dds::SampleCodec> codec_;
  PortQos qos_;
  mutable std::vector<void*> loans_;
  mutable std::vector<dds_sample_info_t> infos_;
  std::atomic<std::uint64_t> stale_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint32_t> missed_at_read_{0};
  std::atomic<bool> received_{false};
};

void validate(const PortQos& q, const std::string& topic) {
  if (q.history_depth == 0) throw DeclarationError("port topic '" + topic + "': QoS history depth must be at least 1");
  if (q.deadline_ns < 0 || q.max_age_ns < 0 || q.liveliness_lease_ns < 0) {
    throw DeclarationError("port topic '" + topic + "': QoS times must not be negative");
  }
}

}  // namespace

struct DdsTransport::Impl {
  struct Topic {
    std::string port_topic;  // as first opened
    slate::PortType type;
    dds_entity_t topic = 0;
    bool has_writer = false;
  };
  std::uint32_t domain_id = 0;
  dds_entity_t participant = 0;
  mutable std::mutex mutex;             // setup only
  std::map<std::string, PortQos> qos;   // by DDS topic name
  std::map<std::string, Topic> topics;  // by DDS topic name

  // Keyed by the DDS name, so "/a/b" and "a/b" are one topic.
  Topic& topicFor(const std::string& port_topic, const slate::PortType& type) {
    const std::string name = ddsTopicName(port_topic);
    auto it = topics.find(name);
    if (it != topics.end()) {
      if (!(it->second.type == type)) {
        throw DeclarationError("port topic '" + port_topic + "' carries " + it->second.type.name + " (" +
                               std::to_string(it->second.type.size) + " bytes), not " + type.name + " (" +
                               std::to_string(type.size) + " bytes)");
      }
      return it->second;
    }
    const dds::Binding& b = dds::bindingFor(type);
    const dds_entity_t t = dds_create_topic(participant, b.descriptor, name.c_str(), nullptr, nullptr);
    if (t < 0) {
      throw DeclarationError(ddsError("dds_create_topic", t) + " for '" + name + "' as " + ddsTypeName(type) +
                             " (is the topic open with another type in this process?)");
    }
    return topics.emplace(name, Topic{port_topic, type, t, false}).first->second;
  }
};

DdsTransport::DdsTransport(DdsTransportParams params) : impl_(std::make_unique<Impl>()) {
  if (params.domain_id > 232) {
    throw std::invalid_argument("DdsTransport: domain id " + std::to_string(params.domain_id) + " is above 232");
  }
  std::string config = params.config;
  if (config.empty()) {
    const char* uri = std::getenv("CYCLONEDDS_URI");
    config = (uri != nullptr && *uri != '\0') ? std::string(uri) : loopbackConfig();
  }
  impl_->domain_id = params.domain_id;
  DomainRegistry::get().acquire(params.domain_id, config);
  impl_->participant = dds_create_participant(params.domain_id, nullptr, nullptr);
  if (impl_->participant < 0) {
    const dds_return_t rc = impl_->participant;
    DomainRegistry::get().release(params.domain_id);
    throw std::runtime_error(ddsError("dds_create_participant", rc));
  }
}

DdsTransport::~DdsTransport() {
  dds_delete(impl_->participant);
  DomainRegistry::get().release(impl_->domain_id);
}

void DdsTransport::setQos(const std::string& topic, const PortQos& qos) {
  const std::string name = ddsTopicName(topic);
  validate(qos, topic);
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->qos[name] = qos;
}

PortQos DdsTransport::qos(const std::string& topic, const slate::PortType& type) const {
  const std::string name = ddsTopicName(topic);
  std::lock_guard<std::mutex> lock(impl_->mutex);
  auto it = impl_->qos.find(name);
  return it != impl_->qos.end() ? it->second : defaultQos(type);
}

std::unique_ptr<slate::PortWriterChannel> DdsTransport::advertise(const std::string& topic,
                                                                  const slate::PortType& type) {
  const PortQos q = qos(topic, type);
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Impl::Topic& t = impl_->topicFor(topic, type);
  if (t.has_writer) throw DeclarationError("port topic '" + topic + "' already has a publisher in this transport");
  dds_qos_t* dq = makeQos(q, 0);
  const dds_entity_t w = dds_create_writer(impl_->participant, t.topic, dq, nullptr);
  dds_delete_qos(dq);
  if (w < 0) throw std::runtime_error(ddsError("dds_create_writer", w) + " for '" + topic + "'");
  t.has_writer = true;
  return std::make_unique<DdsWriter>(w, dds::bindingFor(type).make(type));
}

std::unique_ptr<slate::PortReaderChannel> DdsTransport::subscribe(const std::string& topic, const slate::PortType& type,
                                                                  std::size_t depth) {
  if (depth == 0) throw DeclarationError("port topic '" + topic + "': queue depth must be at least 1");
  const PortQos q = qos(topic, type);
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Impl::Topic& t = impl_->topicFor(topic, type);
  dds_qos_t* dq = makeQos(q, depth);
  const dds_entity_t r = dds_create_reader(impl_->participant, t.topic, dq, nullptr);
  dds_delete_qos(dq);
  if (r < 0) throw std::runtime_error(ddsError("dds_create_reader", r) + " for '" + topic + "'");
  return std::make_unique<DdsReader>(r, dds::bindingFor(type).make(type), q, depth);
}

std::uint32_t DdsTransport::domainId() const noexcept { return impl_->domain_id; }

std::vector<std::string> DdsTransport::topics() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<std::string> out;
  for (const auto& [name, t] : impl_->topics) out.push_back(t.port_topic);
  return out;
}

std::string DdsTransport::ddsTopicName(const std::string& topic) {
  std::string_view t(topic);
  if (!t.empty() && t.front() == '/') t.remove_prefix(1);
  auto bad = [&](const char* why) {
    return DeclarationError("port topic '" + topic + "' is not a ROS 2 topic name: " + why);
  };
  if (t.empty()) throw bad("empty");
  if (t.front() >= '0' && t.front() <= '9') throw bad("starts with a digit");
  if (t.back() == '/') throw bad("ends with '/'");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '/';
    if (!ok) throw bad("only letters, digits, '_' and '/' are allowed");
    if (c == '/' && i + 1 < t.size() && t[i + 1] == '/') throw bad("contains '//'");
  }
  return "rt/" + std::string(t);
}

std::string DdsTransport::ddsTypeName(const slate::PortType& type) {
  return dds::bindingFor(type).descriptor->m_typename;
}

PortQos DdsTransport::defaultQos(const slate::PortType& type) { return dds::bindingFor(type).qos; }

}  // namespace domo::ports
