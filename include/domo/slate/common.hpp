#pragma once
// Identifiers, cycle information and declaration errors shared by every Slate object (thesis
// §5.2.1, docs/slate.md).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace domo::slate {

/// Index of a module in its process (declaration order).
using ModuleId = std::uint16_t;
inline constexpr ModuleId kNoModule = 0xFFFF;

/// What the scheduler tells every object about the cycle it runs in.
struct CycleInfo {
  std::int64_t index = -1;      // cycle number: the quantum this cycle runs in, counted from start()
  std::int64_t time_ns = 0;     // nominal start of the quantum (start time + index * quantum), ns
  std::int64_t quantum_ns = 0;  // the scheduler's time quantum, ns
  std::int64_t started_ns = 0;  // when the cycle actually started on the process clock, ns

  double time() const noexcept { return 1e-9 * static_cast<double>(time_ns); }
};

/// Why an FSA changed state (recorded in the trace).
enum class TransitionReason : std::uint8_t {
  returned,        // the state's callable returned the next state
  timeout,         // the state's timeout expired (§5.2.1: "automatically advance to a defined next state")
  resource_lost,   // the module lost a resource the FSA needs (§5.2.1: reset to the idle state)
  readiness_lost,  // a manual skill lost its readiness (§5.3.3)
  reset,           // reset() was called
};
std::string_view toString(TransitionReason r) noexcept;

/// Why an arbitrator's wire changed owner (recorded in the trace).
enum class OwnershipReason : std::uint8_t {
  acquired,  // nobody owned it; the highest-priority requester takes it
  priority,  // a requester with a higher priority took it (after the hysteresis)
  released,  // the owner released it; the next-highest requester takes it (or nobody)
};
std::string_view toString(OwnershipReason r) noexcept;

/// A bad declaration (duplicate name, several writers without an arbitrator, NaN priority, period
/// not a multiple of the quantum, ...). Thrown at declaration or at Process::start(), never while
/// the process runs. The message names the object and the problem.
class DeclarationError : public std::invalid_argument {
 public:
  explicit DeclarationError(const std::string& what) : std::invalid_argument("slate: " + what) {}
};

}  // namespace domo::slate
