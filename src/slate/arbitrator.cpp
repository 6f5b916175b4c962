#include "domo/slate/arbitrator.hpp"

#include <cmath>
#include <limits>

#include "domo/slate/module.hpp"

namespace domo::slate {

std::string_view toString(TransitionReason r) noexcept {
  switch (r) {
    case TransitionReason::returned: return "returned";
    case TransitionReason::timeout: return "timeout";
    case TransitionReason::resource_lost: return "resource_lost";
    case TransitionReason::readiness_lost: return "readiness_lost";
    case TransitionReason::reset: return "reset";
  }
  return "unknown";
}

std::string_view toString(OwnershipReason r) noexcept {
  switch (r) {
    case OwnershipReason::acquired: return "acquired";
    case OwnershipReason::priority: return "priority";
    case OwnershipReason::released: return "released";
  }
  return "unknown";
}

Arbitrator::Arbitrator(std::string name, int hysteresis_ms, std::int64_t quantum_ns, std::uint16_t index)
    : name_(std::move(name)), hysteresis_ms_(hysteresis_ms), hysteresis_ns_(msToNs(hysteresis_ms)), index_(index) {
  if (hysteresis_ms < 0) {
    throw DeclarationError("arbitrator '" + name_ + "': hysteresis " + std::to_string(hysteresis_ms) +
                           " ms is negative");
  }
  if (hysteresis_ns_ % quantum_ns != 0) {
    throw DeclarationError("arbitrator '" + name_ + "': hysteresis " + std::to_string(hysteresis_ms) +
                           " ms is not a multiple of the " + std::to_string(quantum_ns / kNanosecondsPerMillisecond) +
                           " ms quantum");
  }
}

void Arbitrator::addCandidate(ModuleId m, double fixed_priority, const std::string& module_name) {
  if (!std::isfinite(fixed_priority)) {
    throw DeclarationError("module '" + module_name + "': fixed priority on arbitrator '" + name_ + "' is " +
                           (std::isnan(fixed_priority) ? "NaN" : "infinite") + "; priorities must be finite");
  }
  if (candidateOf(m) >= 0) {
    throw DeclarationError("module '" + module_name + "' declares a priority on arbitrator '" + name_ + "' twice");
  }
  if (candidates_.size() >= static_cast<std::size_t>(std::numeric_limits<std::int16_t>::max())) {
    throw DeclarationError("arbitrator '" + name_ + "': too many competing modules");
  }
  if (candidate_of_module_.size() <= m) candidate_of_module_.resize(static_cast<std::size_t>(m) + 1, -1);
  candidate_of_module_[m] = static_cast<std::int16_t>(candidates_.size());
  Candidate c;
  c.module = m;
  c.fixed = fixed_priority;
  candidates_.push_back(c);
}

void Arbitrator::finalize(std::size_t module_count) {
  if (candidate_of_module_.size() < module_count) candidate_of_module_.resize(module_count, -1);
}

Status Arbitrator::adjust(ModuleId m, double increment) noexcept {
  const int c = candidateOf(m);
  if (c < 0 || !std::isfinite(increment)) {
    ++rejected_;
    return Status::invalid_input;
  }
  candidates_[c].increment += increment;
  return Status::ok;
}

Status Arbitrator::request(ModuleId m) noexcept {
  const int c = candidateOf(m);
  if (c < 0) return Status::invalid_input;
  candidates_[c].requesting = true;
  return Status::ok;
}

Status Arbitrator::release(ModuleId m) noexcept {
  const int c = candidateOf(m);
  if (c < 0) return Status::invalid_input;
  candidates_[c].requesting = false;
  return Status::ok;
}

void Arbitrator::arbitrate(const CycleInfo& cycle, TraceBuffer& trace) noexcept {
  // §5.2.1: "At the end of the cycle, the arbitrator grants control of the wire to the module with
  // the highest priority ... At the start of each cycle, the module's priority reverts to its fixed
  // value". Ties keep the owner, then favour the earlier declaration.
  int best = -1;
  double best_priority = -std::numeric_limits<double>::infinity();
  bool best_boosted = false;
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    Candidate& c = candidates_[i];
    c.last_effective = c.fixed + c.increment;
    const bool boosted = c.increment > 0.0;
    c.increment = 0.0;
    if (!c.requesting) continue;
    const bool better = best < 0 || c.last_effective > best_priority ||
                        (c.last_effective == best_priority && static_cast<int>(i) == owner_);
    if (better) {
      best = static_cast<int>(i);
      best_priority = c.last_effective;
      best_boosted = boosted;
    }
  }
  int next = owner_;
  OwnershipReason reason = OwnershipReason::priority;
  if (owner_ < 0) {
    next = best;
    reason = OwnershipReason::acquired;
  } else if (!candidates_[owner_].requesting) {
    next = best;  // handed on at once, whatever the hysteresis (§5.3.3)
    reason = OwnershipReason::released;
  } else if (best != owner_ && best_priority > candidates_[owner_].last_effective && cycle.time_ns >= hold_until_ns_) {
    next = best;  // §5.2.1: "a hysteresis setting in the arbitrator prevents rapid switching"
    reason = OwnershipReason::priority;
  } else if (best == owner_ && best_boosted) {
    // The owner won this cycle with a dynamic increment: the hysteresis stretches its claim, so
    // adjustments sent more often than the hysteresis keep control (§5.2.2's inhibit thread).
    hold_until_ns_ = cycle.time_ns + hysteresis_ns_;
  }
  if (next == owner_) return;
  if (owner_ >= 0 && candidates_[owner_].requesting) ++candidates_[owner_].losses;
  TraceEvent e;
  e.kind = TraceKind::ownership;
  e.reason = static_cast<std::uint8_t>(reason);
  e.subject = index_;
  e.from = owner_ < 0 ? -1 : candidates_[owner_].module;
  e.to = next < 0 ? -1 : candidates_[next].module;
  e.cycle = cycle.index;
  e.time_ns = cycle.time_ns;
  e.value = next < 0 ? 0.0 : candidates_[next].last_effective;
  trace.record(e);
  owner_ = next;
  owner_since_ns_ = cycle.time_ns;
  hold_until_ns_ = cycle.time_ns + hysteresis_ns_;
  ++owner_changes_;
}

}  // namespace domo::slate
