#include "domo/slate/scheduler.hpp"

#include <algorithm>

namespace domo::slate {

Scheduler::Scheduler(int quantum_ms) : quantum_ms_(quantum_ms), quantum_ns_(msToNs(quantum_ms)) {
  if (quantum_ms <= 0) {
    throw DeclarationError("scheduler quantum " + std::to_string(quantum_ms) + " ms must be positive");
  }
}

std::size_t Scheduler::add(Schedulable& object, int period_ms, std::string full_name) {
  if (period_ms <= 0) {
    throw DeclarationError("'" + full_name + "': period " + std::to_string(period_ms) + " ms must be positive");
  }
  if (period_ms % quantum_ms_ != 0) {
    throw DeclarationError("'" + full_name + "': period " + std::to_string(period_ms) +
                           " ms is not a multiple of the " + std::to_string(quantum_ms_) + " ms quantum");
  }
  Entry e;
  e.object = &object;
  e.name = std::move(full_name);
  e.period_ms = period_ms;
  e.period_quanta = period_ms / quantum_ms_;
  entries_.push_back(std::move(e));
  return entries_.size() - 1;
}

bool Scheduler::dueThisCycle(std::size_t entry) const noexcept {
  return entry < entries_.size() && entries_[entry].ran_this_cycle;
}

void Scheduler::start(const Clock& clock) noexcept {
  epoch_ns_ = clock.nowNs();
  last_index_ = -1;
  for (Entry& e : entries_) e.due = 0;
}

std::int64_t Scheduler::beginCycle(const Clock& clock, CycleInfo& cycle) noexcept {
  const std::int64_t now = clock.nowNs();
  std::int64_t index = (now - epoch_ns_) / quantum_ns_;
  if (index <= last_index_) index = last_index_ + 1;
  const std::int64_t skipped = last_index_ < 0 ? 0 : index - last_index_ - 1;
  last_index_ = index;
  cycle.index = index;
  cycle.time_ns = epoch_ns_ + index * quantum_ns_;
  cycle.quantum_ns = quantum_ns_;
  cycle.started_ns = now;
  CycleStats& s = cycle_stats_;
  s.skipped_quanta += static_cast<std::uint64_t>(skipped);
  s.last_start_lag_ns = std::max<std::int64_t>(0, now - cycle.time_ns);
  s.max_start_lag_ns = std::max(s.max_start_lag_ns, s.last_start_lag_ns);
  return skipped;
}

void Scheduler::recordStart(Entry& e, const CycleInfo& cycle, std::int64_t start_ns) noexcept {
  ObjectStats& s = e.stats;
  // Lag: how late the update starts relative to the nominal time it was due (§5.2.1).
  s.last_lag_ns = std::max<std::int64_t>(0, start_ns - (epoch_ns_ + e.due * quantum_ns_));
  s.max_lag_ns = std::max(s.max_lag_ns, s.last_lag_ns);
  if (s.last_start_ns >= 0) s.last_interval_ns = start_ns - s.last_start_ns;
  s.last_start_ns = start_ns;
  ++s.runs;
  e.ran_this_cycle = true;
  // Next due quantum, keeping the phase; whole periods that already passed are missed runs.
  e.due += e.period_quanta;
  if (e.due <= cycle.index) {
    const std::int64_t behind = (cycle.index - e.due) / e.period_quanta + 1;
    s.missed += static_cast<std::uint64_t>(behind);
    e.due += behind * e.period_quanta;
  }
}

std::int64_t Scheduler::endCycle(const Clock& clock, const CycleInfo& cycle) noexcept {
  const std::int64_t end = clock.nowNs();
  CycleStats& s = cycle_stats_;
  ++s.cycles;
  s.last_duration_ns = end - cycle.started_ns;
  s.max_duration_ns = std::max(s.max_duration_ns, s.last_duration_ns);
  s.last_overrun_ns = end - (cycle.time_ns + quantum_ns_);
  if (s.last_overrun_ns > 0) {
    ++s.overruns;
    s.max_overrun_ns = std::max(s.max_overrun_ns, s.last_overrun_ns);
  }
  return s.last_overrun_ns;
}

}  // namespace domo::slate
