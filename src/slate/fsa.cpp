#include "domo/slate/fsa.hpp"

#include <limits>

#include "domo/slate/module.hpp"

namespace domo::slate {

Fsa::StateId Fsa::addState(std::string name, Body body) {
  if (name.empty()) throw DeclarationError("FSA '" + name_ + "': a state needs a name");
  for (const State& s : states_) {
    if (s.name == name) throw DeclarationError("FSA '" + name_ + "': duplicate state name '" + name + "'");
  }
  if (!body) throw DeclarationError("FSA '" + name_ + "': state '" + name + "' has no callable");
  if (states_.size() >= kStay) throw DeclarationError("FSA '" + name_ + "': too many states");
  State s;
  s.name = std::move(name);
  s.body = std::move(body);
  states_.push_back(std::move(s));
  return static_cast<StateId>(states_.size() - 1);
}

void Fsa::setTimeout(StateId state, int timeout_ms, StateId next) {
  if (state >= states_.size()) {
    throw DeclarationError("FSA '" + name_ + "': setTimeout on unknown state " + std::to_string(state));
  }
  State& s = states_[state];
  if (timeout_ms <= 0) {
    throw DeclarationError("FSA '" + name_ + "': timeout of state '" + s.name + "' (" + std::to_string(timeout_ms) +
                           " ms) must be positive");
  }
  if (msToNs(timeout_ms) % quantum_ns_ != 0) {
    throw DeclarationError("FSA '" + name_ + "': timeout of state '" + s.name + "' (" + std::to_string(timeout_ms) +
                           " ms) is not a multiple of the " + std::to_string(quantum_ns_ / kNanosecondsPerMillisecond) +
                           " ms quantum");
  }
  if (next >= states_.size()) {
    throw DeclarationError("FSA '" + name_ + "': timeout of state '" + s.name + "' goes to unknown state " +
                           std::to_string(next) + " (add the state first)");
  }
  s.timeout_ms = timeout_ms;
  s.timeout_ns = msToNs(timeout_ms);
  s.timeout_next = next;
}

void Fsa::setIdle(StateId state) {
  if (state >= states_.size()) throw DeclarationError("FSA '" + name_ + "': setIdle on unknown state");
  idle_ = state;
  current_ = state;
}

void Fsa::needs(Arbitrator& resource) {
  for (const Need& n : needs_) {
    if (n.arbitrator == &resource) {
      throw DeclarationError("FSA '" + name_ + "' declares that it needs '" + resource.name() + "' twice");
    }
  }
  needs_.push_back(Need{&resource, 0});
}

void Fsa::validate() const {
  if (states_.empty()) throw DeclarationError("FSA '" + name_ + "' has no states");
  for (const Need& n : needs_) {
    if (!n.arbitrator->competes(module_)) {
      throw DeclarationError("FSA '" + name_ + "' needs '" + n.arbitrator->name() +
                             "' but its module has no priority on that arbitrator (Module::competes)");
    }
  }
}

std::int64_t Fsa::timeInStateNs() const noexcept {
  if (!cycle_ || !entered_set_) return 0;
  return cycle_->time_ns - entered_ns_;
}

void Fsa::enter(StateId next, TransitionReason reason, const CycleInfo& cycle) noexcept {
  if (trace_) {
    TraceEvent e;
    e.kind = TraceKind::fsa_transition;
    e.reason = static_cast<std::uint8_t>(reason);
    e.subject = index_;
    e.from = current_;
    e.to = next;
    e.cycle = cycle.index;
    e.time_ns = cycle.time_ns;
    e.value = static_cast<double>(cycle.time_ns - entered_ns_);
    trace_->record(e);
  }
  current_ = next;
  entered_ns_ = cycle.time_ns;
  just_entered_ = true;
  ++transitions_;
}

void Fsa::update(const CycleInfo& cycle) {
  if (!entered_set_) {
    entered_ns_ = cycle.time_ns;
    entered_set_ = true;
  }
  // (1) §5.2.1: reset to idle when a needed resource was lost.
  bool lost = false;
  for (Need& n : needs_) {
    const std::uint64_t losses = n.arbitrator->involuntaryLosses(module_);
    if (losses != n.seen_losses) {
      n.seen_losses = losses;
      lost = true;
    }
  }
  if (reset_requested_) {
    reset_requested_ = false;
    if (current_ != idle_) enter(idle_, TransitionReason::reset, cycle);
  } else if (lost && current_ != idle_) {
    enter(idle_, TransitionReason::resource_lost, cycle);
  } else {
    // (2) §5.2.1: per-state timeout to a defined next state.
    const State& s = states_[current_];
    if (s.timeout_ns > 0 && cycle.time_ns - entered_ns_ >= s.timeout_ns) {
      enter(s.timeout_next, TransitionReason::timeout, cycle);
    }
  }
  // (3) run the active state; it returns the next state (or kStay).
  pending_reason_ = TransitionReason::returned;
  const StateId next = states_[current_].body();
  just_entered_ = false;
  if (next != kStay && next != current_) {
    if (next < states_.size()) {
      enter(next, pending_reason_, cycle);
    } else {
      ++bad_transitions_;  // a state returned an id that does not exist: stay, and count it
    }
  }
  pending_reason_ = TransitionReason::returned;
}

}  // namespace domo::slate
