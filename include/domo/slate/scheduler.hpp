#pragma once
// Scheduler: Slate's non-preemptive scheduler (thesis §5.2.1). "Each Slate object has a defined
// update period specified in milliseconds but limited to the resolution of the scheduler's time
// quanta of 10ms. Every quanta, the scheduler iterates through its list of objects, determines
// which are scheduled for update, and executes their update method." Objects run in declaration
// order. "If all scheduled objects cannot be updated within the time-window of the quanta, the
// actual update rate will lag the desired rate": the lag is measured per object (start of its
// update minus the nominal time it was due) and per cycle (start lag, and overrun = end of the
// cycle minus its deadline, the start of the next quantum). A late cycle is followed at once by the
// next one; quanta that passed entirely are skipped and counted, and an object that missed whole
// periods runs once and counts the missed runs.
#include <cstdint>
#include <string>
#include <vector>

#include "domo/core/clock.hpp"
#include "domo/slate/common.hpp"

namespace domo::slate {

/// Anything the scheduler updates: threads and FSAs (monostables are decremented by the process).
class Schedulable {
 public:
  virtual ~Schedulable() = default;
  /// One update. Must return within a fraction of the quantum and must not block (§5.2.1).
  virtual void update(const CycleInfo& cycle) = 0;
};

/// Timing of one scheduled object.
struct ObjectStats {
  std::uint64_t runs = 0;             // updates executed
  std::uint64_t missed = 0;           // whole periods skipped because the process lagged
  std::uint64_t faults = 0;           // updates that threw (caught and counted)
  std::int64_t last_lag_ns = 0;       // start of the last update minus the nominal time it was due
  std::int64_t max_lag_ns = 0;        // largest lag seen
  std::int64_t last_duration_ns = 0;  // duration of the last update (0 unless profiling)
  std::int64_t max_duration_ns = 0;   // longest update (0 unless profiling)
  std::int64_t last_start_ns = -1;    // clock time the last update started
  std::int64_t last_interval_ns = 0;  // start-to-start interval of the last two updates (the actual period)
};

/// Timing of the cycles.
struct CycleStats {
  std::uint64_t cycles = 0;            // cycles run
  std::uint64_t overruns = 0;          // cycles that ended after their deadline
  std::uint64_t skipped_quanta = 0;    // quanta in which no cycle started because an earlier one lagged
  std::int64_t last_start_lag_ns = 0;  // actual start minus nominal start of the last cycle
  std::int64_t max_start_lag_ns = 0;
  std::int64_t last_overrun_ns = 0;   // end minus deadline of the last cycle (<= 0: on time)
  std::int64_t max_overrun_ns = 0;    // largest overrun
  std::int64_t last_duration_ns = 0;  // work time of the last cycle
  std::int64_t max_duration_ns = 0;
};

class Scheduler {
 public:
  /// Throws DeclarationError unless quantum_ms > 0.
  explicit Scheduler(int quantum_ms = 10);

  int quantumMs() const noexcept { return quantum_ms_; }
  std::int64_t quantumNs() const noexcept { return quantum_ns_; }

  /// Register an object with an update period (ms, a positive multiple of the quantum; throws
  /// DeclarationError naming the object otherwise). Returns the entry index.
  std::size_t add(Schedulable& object, int period_ms, std::string full_name);

  std::size_t size() const noexcept { return entries_.size(); }
  const std::string& name(std::size_t entry) const { return entries_[entry].name; }
  int periodMs(std::size_t entry) const { return entries_[entry].period_ms; }
  const ObjectStats& stats(std::size_t entry) const { return entries_[entry].stats; }
  const CycleStats& cycleStats() const noexcept { return cycle_stats_; }
  /// True if the entry's object runs in the current cycle (valid during a cycle).
  bool dueThisCycle(std::size_t entry) const noexcept;

  // --- used by Process ------------------------------------------------------------------------
  /// Fix the epoch (time of cycle 0) at the clock's current time.
  void start(const Clock& clock) noexcept;
  /// Begin the next cycle: the quantum the clock is in now, at least the one after the last cycle.
  /// Returns the number of quanta skipped since the previous cycle.
  std::int64_t beginCycle(const Clock& clock, CycleInfo& cycle) noexcept;
  /// Run the objects that are due. A throwing object is counted as a fault (and reported through
  /// on_fault with its entry index); the other objects still run.
  template <typename OnFault>
  void runDue(const CycleInfo& cycle, const Clock& clock, bool profile, OnFault&& on_fault) noexcept;
  /// End the cycle: measure its duration and overrun. Returns the overrun (> 0 if late), ns.
  std::int64_t endCycle(const Clock& clock, const CycleInfo& cycle) noexcept;
  /// Nominal start of the cycle after `cycle`.
  std::int64_t nextCycleNs(const CycleInfo& cycle) const noexcept { return cycle.time_ns + quantum_ns_; }
  std::int64_t epochNs() const noexcept { return epoch_ns_; }

 private:
  struct Entry {
    Schedulable* object = nullptr;
    std::string name;
    int period_ms = 0;
    std::int64_t period_quanta = 1;
    std::int64_t due = 0;  // quantum index at which the next update is due
    bool ran_this_cycle = false;
    ObjectStats stats;
  };

  void recordStart(Entry& e, const CycleInfo& cycle, std::int64_t start_ns) noexcept;

  int quantum_ms_;
  std::int64_t quantum_ns_;
  std::int64_t epoch_ns_ = 0;
  std::int64_t last_index_ = -1;
  std::vector<Entry> entries_;
  CycleStats cycle_stats_;
};

template <typename OnFault>
void Scheduler::runDue(const CycleInfo& cycle, const Clock& clock, bool profile, OnFault&& on_fault) noexcept {
  // With profiling, one clock read per object: the end of one update is the start of the next.
  std::int64_t t = profile ? clock.nowNs() : cycle.started_ns;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    e.ran_this_cycle = false;
    if (e.due > cycle.index) continue;
    recordStart(e, cycle, t);
    try {
      e.object->update(cycle);
    } catch (...) {
      ++e.stats.faults;
      on_fault(i);
    }
    if (profile) {
      const std::int64_t end = clock.nowNs();
      e.stats.last_duration_ns = end - t;
      if (e.stats.last_duration_ns > e.stats.max_duration_ns) e.stats.max_duration_ns = e.stats.last_duration_ns;
      t = end;
    }
  }
}

}  // namespace domo::slate
