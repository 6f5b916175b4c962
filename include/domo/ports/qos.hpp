#pragma once
// Quality of service of a port on a network transport (docs/ports.md, "QoS"). Transport-neutral:
// LocalTransport ignores it; DdsTransport maps it onto the DDS policies of the topic's writer and
// readers.
#include <cstdint>

namespace domo::ports {

enum class Reliability : std::uint8_t {
  best_effort,  // a lost message is not resent (periodic state: the next one replaces it)
  reliable,     // lost messages are resent (commands, events, the trace)
};

struct PortQos {
  Reliability reliability = Reliability::reliable;
  std::uint32_t history_depth = 16;      // the writer keeps the last `history_depth` messages (≥ 1)
  bool transient_local = false;          // a late subscriber gets the writer's kept messages
  std::int64_t deadline_ns = 0;          // a message at least this often, else the link is not alive (0: none)
  std::int64_t max_age_ns = 0;           // older messages are discarded as stale: "no reading" (0: none)
  std::int64_t liveliness_lease_ns = 0;  // the writer's automatic liveliness lease (0: infinite)
};

}  // namespace domo::ports
