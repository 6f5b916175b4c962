#pragma once
// The trace of a Slate process: FSA transitions, wire ownership changes, cycle overruns and object
// faults (thesis §5.2.1 "Tools"; docs/slate.md "Inspection").
//
// No allocation while tracing: the tick records fixed-size events (integer ids, no strings) into a
// ring preallocated at Process::start(). The events are turned into JSON lines only when the ring
// is drained, which happens outside the tick (Process::drainTrace, or the run loop between cycles
// when a sink is set). When the ring is full, new events are dropped and counted; the drained
// output then contains a "trace_dropped" line with the count.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "domo/slate/common.hpp"

namespace domo::slate {

enum class TraceKind : std::uint8_t {
  fsa_transition,  // subject = FSA index in the process, from/to = state ids, reason = TransitionReason
  ownership,  // subject = arbitrator index, from/to = module ids (kNoModule = none), reason = OwnershipReason, value = winner's priority
  overrun,    // the cycle ended after its deadline; value = lag in ns
  fault,      // an object's update threw; subject = scheduler entry index
};

struct TraceEvent {
  TraceKind kind = TraceKind::overrun;
  std::uint8_t reason = 0;    // TransitionReason or OwnershipReason, by kind
  std::uint16_t subject = 0;  // FSA, arbitrator or scheduler entry index, by kind
  std::int32_t from = -1;     // previous state / owner
  std::int32_t to = -1;       // next state / owner
  std::int64_t cycle = 0;     // cycle index
  std::int64_t time_ns = 0;   // nominal cycle time, ns
  double value = 0.0;         // kind-specific: priority, lag (ns) or time in the previous state (ns)
};

/// Fixed-capacity event buffer; record() never allocates.
class TraceBuffer {
 public:
  explicit TraceBuffer(std::size_t capacity = 0) { reserve(capacity); }

  /// Setup time: preallocate room for `capacity` events (0 disables tracing).
  void reserve(std::size_t capacity) {
    events_.clear();
    events_.reserve(capacity);
    capacity_ = capacity;
  }
  std::size_t capacity() const noexcept { return capacity_; }
  bool enabled() const noexcept { return capacity_ > 0; }

  void record(const TraceEvent& e) noexcept {
    if (events_.size() < capacity_) {
      events_.push_back(e);  // within the reserved capacity: no allocation
    } else if (capacity_ > 0) {
      ++dropped_;
    }
  }

  const std::vector<TraceEvent>& events() const noexcept { return events_; }
  std::uint64_t dropped() const noexcept { return dropped_; }
  std::uint64_t droppedTotal() const noexcept { return dropped_total_; }
  /// Forget the buffered events (after they were formatted); keeps the capacity.
  void clear() noexcept {
    events_.clear();
    dropped_total_ += dropped_;
    dropped_ = 0;
  }

 private:
  std::vector<TraceEvent> events_;
  std::size_t capacity_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t dropped_total_ = 0;
};

}  // namespace domo::slate
