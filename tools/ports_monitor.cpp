// domo_ports_monitor: a read-only view of a libdomo system on DDS (docs/ports.md, "Monitor"). It
// finds every publication of the domain through the DDS built-in topics, subscribes to the topics of
// libdomo's message types with a QoS that matches any writer (best effort, volatile, no deadline),
// and prints per topic its type, publishers, liveliness, rate and a summary of the last message.
// It never publishes.
//
//   domo_ports_monitor [--seconds S] [--period P]
//     S: run time (0: until interrupted, the default); P: seconds between reports (1)
//   DOMO_DDS_DOMAIN, DOMO_DDS_CONFIG as for every libdomo program.
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstdarg>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "domo/ports/dds_transport.hpp"
#include "domo/ports/messages.hpp"
#include "domo/ports/transport_config.hpp"
#include "domo/slate/common.hpp"

namespace {

using namespace domo;
using Clock = std::chrono::steady_clock;

std::string rosType(const std::string& dds) {  // "a::msg::dds_::B_" -> "a/msg/B"
  const auto p = dds.find("::msg::dds_::");
  if (p == std::string::npos || dds.empty() || dds.back() != '_') return dds;
  return dds.substr(0, p) + "/msg/" + dds.substr(p + 13, dds.size() - p - 14);
}

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
  char buf[256];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

std::string summary(const ports::JointState& m) {
  if (m.count == 0) return "0 joints";
  return fmt("%u joints, %s %.3f rad", m.count, m.name[0].c_str(), m.position[0]);
}
std::string summary(const ports::JointCommands& m) {
  if (m.count == 0) return "0 joints";
  return fmt("%u joints, %s angle %.3f rad Kps %.2f", m.count, m.name[0].c_str(), m.angle[0], m.stiffness[0]);
}
std::string summary(const ports::SesTargets& m) {
  if (m.count == 0) return "0 targets";
  return fmt("%u targets, %s at theta %.2f phi %.2f", m.count, m.targets[0].label.c_str(), m.targets[0].theta,
             m.targets[0].phi);
}
std::string summary(const ports::CameraFrameInfo& m) {
  return fmt("frame %lld, %s eye, %ux%u", static_cast<long long>(m.index), m.eye == 0 ? "right" : "left", m.width,
             m.height);
}
std::string summary(const ports::Image& m) { return fmt("%ux%u %s", m.width, m.height, m.encoding.c_str()); }
std::string summary(const ports::SkillStatus& m) {
  static const char* outcomes[] = {"running", "succeeded", "failed"};
  return fmt("%s: %s (%s)", m.skill.c_str(), m.stage.c_str(), m.outcome < 3 ? outcomes[m.outcome] : "?");
}
std::string summary(const ports::TraceLine& m) { return std::string(m.text.view().substr(0, 100)); }
std::string summary(const ports::SpeechCommand& m) {
  return fmt("%s \"%s\" (%.2f)", m.command.c_str(), m.text.c_str(), static_cast<double>(m.confidence));
}

class Watch {
 public:
  virtual ~Watch() = default;
  virtual void poll() = 0;
  virtual std::string line(double period_s) = 0;
};

template <typename T>
class TypedWatch final : public Watch {
 public:
  TypedWatch(ports::DdsTransport& t, const std::string& topic) : in_(t, topic, 64), last_(std::make_unique<T>()) {}
  void poll() override {
    while (in_.receive(*last_)) {
      ++count_;
      got_ = true;
    }
  }
  std::string line(double period_s) override {
    const slate::PortLink l = in_.link();
    std::string s = fmt("pubs %d  %-5s  %6.1f msg/s", l.publishers, l.alive ? "alive" : "LOST",
                        static_cast<double>(count_ - reported_) / period_s);
    reported_ = count_;
    if (l.rejected > 0) s += fmt("  rejected %llu", static_cast<unsigned long long>(l.rejected));
    if (got_) s += fmt("  stamp %.3f s  ", 1e-9 * static_cast<double>(in_.lastStampNs())) + summary(*last_);
    return s;
  }

 private:
  slate::InPort<T> in_;
  std::unique_ptr<T> last_;
  std::uint64_t count_ = 0, reported_ = 0;
  bool got_ = false;
};

struct Known {
  std::string dds_type;
  std::unique_ptr<Watch> (*make)(ports::DdsTransport&, const std::string&);
};

template <typename T>
Known known() {
  return {ports::DdsTransport::ddsTypeName(slate::PortCodec<T>::type()),
          [](ports::DdsTransport& t, const std::string& topic) -> std::unique_ptr<Watch> {
            return std::make_unique<TypedWatch<T>>(t, topic);
          }};
}

struct Topic {
  std::string dds_type;
  std::unique_ptr<Watch> watch;  // null: not a libdomo message type (or a conflicting one)
  std::string note;
};

int run(double seconds, double period) {
  const ports::TransportConfig config = ports::transportConfigFromEnvironment();
  ports::TransportConfig dds = config;
  dds.kind = ports::TransportKind::dds;
  auto base = ports::makeTransport(dds);
  auto& transport = dynamic_cast<ports::DdsTransport&>(*base);
  const Known types[] = {known<ports::JointState>(),      known<ports::JointCommands>(), known<ports::SesTargets>(),
                         known<ports::CameraFrameInfo>(), known<ports::Image>(),         known<ports::SkillStatus>(),
                         known<ports::TraceLine>(),       known<ports::SpeechCommand>()};

  // A participant of our own for the built-in publication topic (the transport made the domain).
  const dds_entity_t participant = dds_create_participant(transport.domainId(), nullptr, nullptr);
  const dds_entity_t pubs = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  if (participant < 0 || pubs < 0) {
    std::fprintf(stderr, "domo_ports_monitor: cannot read the DDS built-in topics\n");
    return 1;
  }
  ports::PortQos any;  // matches every writer
  any.reliability = ports::Reliability::best_effort;
  any.history_depth = 1;

  std::map<std::string, Topic> topics;
  const auto start = Clock::now();
  auto next_report = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
  for (;;) {
    void* samples[32] = {nullptr};
    dds_sample_info_t infos[32];
    const dds_return_t n = dds_take(pubs, samples, infos, 32, 32);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      const std::string name = ep->topic_name, type = ep->type_name;
      if (name.rfind("rt/", 0) != 0 || topics.count(name) > 0) continue;
      Topic& t = topics[name];
      t.dds_type = type;
      const std::string port_topic = name.substr(3);
      for (const Known& k : types) {
        if (k.dds_type != type) continue;
        try {
          transport.setQos(port_topic, any);
          t.watch = k.make(transport, port_topic);
        } catch (const std::exception& e) {
          t.note = e.what();
        }
      }
      if (!t.watch && t.note.empty()) t.note = "not a libdomo message type: not read";
    }
    if (n > 0) dds_return_loan(pubs, samples, n);

    for (auto& [name, t] : topics) {
      if (t.watch) t.watch->poll();
    }
    const auto now = Clock::now();
    if (now >= next_report) {
      std::printf("t=%.1f s  domain %u  %zu topics\n", std::chrono::duration<double>(now - start).count(),
                  transport.domainId(), topics.size());
      for (auto& [name, t] : topics) {
        std::printf("  /%-28s %-28s %s\n", name.substr(3).c_str(), rosType(t.dds_type).c_str(),
                    t.watch ? t.watch->line(period).c_str() : t.note.c_str());
      }
      std::fflush(stdout);
      next_report += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
    }
    if (seconds > 0 && now - start >= std::chrono::duration<double>(seconds)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  dds_delete(participant);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 0, period = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--seconds" || a == "--period") && i + 1 < argc) {
      char* end = nullptr;
      const double v = std::strtod(argv[++i], &end);
      if (*end != '\0' || v < 0 || (a == "--period" && v <= 0)) {
        std::fprintf(stderr, "domo_ports_monitor: bad value for %s\n", a.c_str());
        return 2;
      }
      (a == "--seconds" ? seconds : period) = v;
    } else {
      std::fprintf(stderr, "usage: domo_ports_monitor [--seconds S] [--period P]\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  try {
    return run(seconds, period);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "domo_ports_monitor: %s\n", e.what());
    return 1;
  }
}
