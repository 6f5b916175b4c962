#pragma once
// Raise: a declared dynamic-priority increment (thesis §5.2.1: "any thread may add dynamic increments
// to a module's priority"). A module declares, in its constructor, each module it may raise, on which
// arbitrator and by how much (Module::raises); the declaration returns the handle that performs the
// raise at run time. Arbitrator::adjust is not public, so a raise that was not declared does not
// compile, and a declaration whose target does not compete on the arbitrator fails at Process::add.
// The declarations are what Process::wiring(), wiringDot() and priorityTable() print.
#include <cstdint>
#include <string>

#include "domo/core/status.hpp"
#include "domo/slate/common.hpp"

namespace domo::slate {

class Arbitrator;
class Module;

/// One declared raise, owned by the raising module.
struct RaiseDeclaration {
  const Arbitrator* arbitrator = nullptr;
  ModuleId raiser = kNoModule;
  ModuleId target = kNoModule;
  double increment = 0.0;       // the declared increment (raise() adds exactly this)
  std::string why;              // what the raise is for (printed by the wiring; may be empty)
  std::uint64_t performed = 0;  // raises accepted at run time (raise() and raiseBy())
};

/// The handle of a declared raise. Copyable; valid as long as the declaring module's process.
class Raise {
 public:
  Raise() = default;
  /// Add the declared increment to the target's priority for this cycle. Never allocates or throws.
  /// Status::invalid_input from an empty handle.
  Status raise() const noexcept;
  /// Add another finite increment on the same declared edge (e.g. one proportional to a percept).
  Status raiseBy(double increment) const noexcept;
  bool declared() const noexcept { return decl_ != nullptr; }
  const RaiseDeclaration& declaration() const noexcept { return *decl_; }
  ModuleId target() const noexcept { return decl_ ? decl_->target : kNoModule; }

 private:
  friend class Module;
  Raise(Arbitrator* arbitrator, RaiseDeclaration* decl) noexcept : arbitrator_(arbitrator), decl_(decl) {}

  Arbitrator* arbitrator_ = nullptr;
  RaiseDeclaration* decl_ = nullptr;
};

}  // namespace domo::slate
