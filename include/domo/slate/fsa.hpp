#pragma once
// Fsa: a time-contingent finite state automaton (thesis §5.2.1). "Each state of the FSA is
// implemented as a class method of a module. The active state is periodically called by the
// scheduler at a defined update rate. At the end of each call, the class method optionally returns
// the next FSA state. Each state also has an associated timeout. If the FSA remains in a given state
// longer than the timeout, the active state will automatically advance to a defined next state.
// Optionally, an FSA will automatically reset to an idle state if it loses control of a robot
// resource, such as motor control of a joint."
//
// One update: (1) if the module lost, since the last update, a resource the FSA needs (needs()),
// and the FSA is not idle, it resets to the idle state; otherwise (2) if the time in the current
// state has reached its timeout, it advances to the state's timeout target; then (3) the current
// state's callable runs; its return value (kStay, or a state id) is the state of the next update.
// A state entered by (1) or (2) runs in the same update; justEntered() is true in the first call
// of a state. Time in state counts from the nominal time of the cycle the state was entered.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "domo/slate/arbitrator.hpp"
#include "domo/slate/scheduler.hpp"
#include "domo/slate/trace.hpp"

namespace domo::slate {

class Fsa final : public Schedulable {
 public:
  using StateId = std::uint16_t;
  /// Returned by a state to stay in it.
  static constexpr StateId kStay = 0xFFFF;
  using Body = std::function<StateId()>;

  // --- declaration (throws DeclarationError) ----------------------------------------------------
  /// Add a state. The first state added is the idle state unless setIdle() says otherwise.
  StateId addState(std::string name, Body body);
  /// Leave `state` for `next` after timeout_ms in it (a positive multiple of the quantum).
  void setTimeout(StateId state, int timeout_ms, StateId next);
  void setIdle(StateId state);
  /// Reset to the idle state when the module loses the wires of `resource` while it still
  /// requests them (the module must compete on it).
  void needs(Arbitrator& resource);

  // --- run time ---------------------------------------------------------------------------------
  StateId current() const noexcept { return current_; }
  StateId idle() const noexcept { return idle_; }
  const std::string& stateName(StateId s) const { return states_.at(s).name; }
  const std::string& currentName() const { return states_.at(current_).name; }
  std::size_t stateCount() const noexcept { return states_.size(); }
  /// Time in the current state at the current cycle, ns.
  std::int64_t timeInStateNs() const noexcept;
  double timeInState() const noexcept { return nsToSeconds(timeInStateNs()); }
  /// True during the first call of a state after entering it.
  bool justEntered() const noexcept { return just_entered_; }
  std::uint64_t transitions() const noexcept { return transitions_; }
  /// Times a state returned an id that is not a state of this FSA (the FSA stayed where it was).
  std::uint64_t badTransitions() const noexcept { return bad_transitions_; }
  /// Annotate the transition the running state is about to return (default: returned).
  void setReason(TransitionReason r) noexcept { pending_reason_ = r; }
  /// Go to the idle state at the next update (reason reset).
  void reset() noexcept { reset_requested_ = true; }

  const std::string& name() const noexcept { return name_; }
  ModuleId module() const noexcept { return module_; }
  int periodMs() const noexcept { return period_ms_; }
  std::uint16_t index() const noexcept { return index_; }
  int timeoutMs(StateId s) const { return states_.at(s).timeout_ms; }
  StateId timeoutNext(StateId s) const { return states_.at(s).timeout_next; }

  void update(const CycleInfo& cycle) override;

 private:
  friend class Module;
  friend class Process;

  struct State {
    std::string name;
    Body body;
    int timeout_ms = 0;
    std::int64_t timeout_ns = 0;
    StateId timeout_next = kStay;
  };
  struct Need {
    Arbitrator* arbitrator = nullptr;
    std::uint64_t seen_losses = 0;
  };

  Fsa(std::string name, int period_ms, ModuleId module, std::uint16_t index, std::int64_t quantum_ns,
      TraceBuffer* trace, const CycleInfo* cycle)
      : name_(std::move(name)),
        period_ms_(period_ms),
        module_(module),
        index_(index),
        quantum_ns_(quantum_ns),
        trace_(trace),
        cycle_(cycle) {}

  void validate() const;  // at Process::start()
  void enter(StateId next, TransitionReason reason, const CycleInfo& cycle) noexcept;

  std::string name_;
  int period_ms_;
  ModuleId module_;
  std::uint16_t index_;
  std::int64_t quantum_ns_;
  TraceBuffer* trace_;
  const CycleInfo* cycle_;
  std::vector<State> states_;
  std::vector<Need> needs_;
  StateId idle_ = 0;
  StateId current_ = 0;
  std::int64_t entered_ns_ = 0;
  bool entered_set_ = false;
  bool just_entered_ = true;
  bool reset_requested_ = false;
  TransitionReason pending_reason_ = TransitionReason::returned;
  std::uint64_t transitions_ = 0;
  std::uint64_t bad_transitions_ = 0;
};

}  // namespace domo::slate
