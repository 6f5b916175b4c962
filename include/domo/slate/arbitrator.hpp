#pragma once
// Arbitrator: resolves write conflicts on the wires it governs (thesis §5.2.1). Every module that
// competes has a fixed priority, hard-coded in its definition (Module::competes). During a cycle
// any thread may add dynamic increments to a module's priority (a declared Raise, raise.hpp); at the end of the cycle
// the requesting module with the highest priority is granted the wires, and all increments revert
// to zero, so a module must keep sending adjustments to keep control. The hysteresis prevents rapid
// switching: a module granted the wires keeps them for at least hysteresis_ms (§5.2.2: "AvoidLight
// is active for at least 1000ms") unless it releases them, and each later cycle in which the owner
// wins with a positive dynamic increment renews that hold, so a module that raises its priority
// more often than the hysteresis keeps control without gaps (docs/slate.md, "Arbitration").
//
// Requests: a module competes while it requests the wires. Writing any governed wire is a request;
// request() makes one without writing; release() withdraws it, and the arbitrator hands the wires to
// the next-highest requester at once (§5.3.3: success or failure relinquishes the resource).
// Ties keep the current owner, otherwise the module that declared its priority first wins.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "domo/core/status.hpp"
#include "domo/slate/common.hpp"
#include "domo/slate/trace.hpp"

namespace domo::slate {

class Module;
class Process;

class Arbitrator {
 public:
  Arbitrator(const Arbitrator&) = delete;
  Arbitrator& operator=(const Arbitrator&) = delete;

  const std::string& name() const noexcept { return name_; }
  std::uint16_t index() const noexcept { return index_; }
  int hysteresisMs() const noexcept { return hysteresis_ms_; }

  // --- run time (never allocates or throws) ---------------------------------------------------

  /// Compete for the wires from this cycle's arbitration on (writing a governed wire does this).
  Status request(ModuleId m) noexcept;
  /// Stop competing; if m owns the wires they pass to the next-highest requester at the end of
  /// this cycle, regardless of the hysteresis.
  Status release(ModuleId m) noexcept;

  /// The module that owns the wires this cycle (kNoModule when none).
  ModuleId owner() const noexcept { return owner_ < 0 ? kNoModule : candidates_[owner_].module; }
  bool owns(ModuleId m) const noexcept { return owner_ >= 0 && candidates_[owner_].module == m; }
  bool requesting(ModuleId m) const noexcept {
    const int c = candidateOf(m);
    return c >= 0 && candidates_[c].requesting;
  }
  bool competes(ModuleId m) const noexcept { return candidateOf(m) >= 0; }
  /// The module's fixed priority (NaN if it does not compete here).
  double fixedPriority(ModuleId m) const noexcept {
    const int c = candidateOf(m);
    return c >= 0 ? candidates_[c].fixed : std::numeric_limits<double>::quiet_NaN();
  }
  /// Fixed priority plus this cycle's increments so far.
  double currentPriority(ModuleId m) const noexcept {
    const int c = candidateOf(m);
    return c >= 0 ? candidates_[c].fixed + candidates_[c].increment : std::numeric_limits<double>::quiet_NaN();
  }
  /// The priority the module had in the last arbitration (fixed + that cycle's increments).
  double lastPriority(ModuleId m) const noexcept {
    const int c = candidateOf(m);
    return c >= 0 ? candidates_[c].last_effective : std::numeric_limits<double>::quiet_NaN();
  }
  /// True if some module raised m above its fixed priority in the last arbitration (a request such
  /// as TaskRequest's; false when m does not compete here).
  bool wasRaised(ModuleId m) const noexcept { return lastPriority(m) > fixedPriority(m) + 1e-9; }
  /// Nominal time at which the current owner was granted the wires (ns; -1 if never).
  std::int64_t ownerSinceNs() const noexcept { return owner_since_ns_; }
  /// Until this nominal time (ns) the owner cannot be displaced by a higher priority.
  std::int64_t holdUntilNs() const noexcept { return hold_until_ns_; }
  /// How many times module m lost the wires while still requesting them (FSAs watch this).
  std::uint64_t involuntaryLosses(ModuleId m) const noexcept {
    const int c = candidateOf(m);
    return c >= 0 ? candidates_[c].losses : 0;
  }
  std::uint64_t ownerChanges() const noexcept { return owner_changes_; }
  std::uint64_t rejectedAdjustments() const noexcept { return rejected_; }
  std::size_t candidateCount() const noexcept { return candidates_.size(); }
  ModuleId candidateModule(std::size_t i) const noexcept { return candidates_[i].module; }

 private:
  friend class Process;
  friend class Module;
  friend class Raise;  // the only way to add an increment is a declared raise (raise.hpp)

  struct Candidate {
    ModuleId module = kNoModule;
    double fixed = 0.0;                                                // hard-coded priority of the module
    double increment = 0.0;                                            // dynamic increments this cycle
    double last_effective = std::numeric_limits<double>::quiet_NaN();  // priority at the last arbitration
    bool requesting = false;
    std::uint64_t losses = 0;
  };

  Arbitrator(std::string name, int hysteresis_ms, std::int64_t quantum_ns, std::uint16_t index);
  /// Add `increment` to module m's priority for this cycle only (through a Raise). Rejects NaN/inf
  /// increments and modules without a fixed priority on this arbitrator (Status::invalid_input; counted).
  Status adjust(ModuleId m, double increment) noexcept;

  int candidateOf(ModuleId m) const noexcept { return m < candidate_of_module_.size() ? candidate_of_module_[m] : -1; }
  void addCandidate(ModuleId m, double fixed_priority, const std::string& module_name);
  void finalize(std::size_t module_count);
  /// End of cycle: grant the wires, revert the increments (§5.2.1).
  void arbitrate(const CycleInfo& cycle, TraceBuffer& trace) noexcept;

  std::string name_;
  int hysteresis_ms_ = 0;
  std::int64_t hysteresis_ns_ = 0;
  std::uint16_t index_ = 0;
  std::vector<Candidate> candidates_;
  std::vector<std::int16_t> candidate_of_module_;
  int owner_ = -1;
  std::int64_t owner_since_ns_ = -1;
  std::int64_t hold_until_ns_ = 0;  // the owner cannot be displaced by priority before this time
  std::uint64_t owner_changes_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace domo::slate
