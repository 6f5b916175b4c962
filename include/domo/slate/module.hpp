#pragma once
// Module: "an instance of a Python class. Its function is to encapsulate a group of related Slate
// objects within a shared namespace. As modules are readily parameterized, it is straight forward to
// define multiple module instances acting on different robot limbs or perceptual streams" (thesis
// §5.2.1). A libdomo module is a C++ class derived from Module and created with Process::add. Its
// constructor declares, once, what inspection prints and start() checks: its threads and FSAs with
// their periods, the wires it reads and writes, its fixed priority on each arbitrator it competes
// on, and the other modules whose priority it may raise (raise.hpp), as BehaviorTree.CPP nodes
// declare their ports. See docs/slate.md for a worked example.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "domo/slate/process.hpp"
#include "domo/slate/raise.hpp"

namespace domo::slate {

class Module {
 public:
  virtual ~Module();
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  const std::string& name() const noexcept { return name_; }
  ModuleId id() const noexcept { return id_; }
  Process& process() const noexcept { return *process_; }

  // --- declarations (throw DeclarationError; only before Process::start) ------------------------
  /// A thread running `body` every period_ms (a positive multiple of the quantum).
  Thread& addThread(std::string name, int period_ms, Thread::Body body);
  /// An FSA updated every period_ms; add its states on the returned object.
  Fsa& addFsa(std::string name, int period_ms);
  /// Declare that this module writes `wire`. A single-writer wire accepts one writer module; an
  /// arbitrated wire requires the module to compete on its arbitrator (checked at start()).
  template <typename T>
  Writer<T> writes(Wire<T>& wire);
  /// Declare that this module reads `wire`.
  template <typename T>
  Reader<T> reads(Wire<T>& wire);
  /// The module's fixed priority on an arbitrator (finite; NaN or infinite throws).
  void competes(Arbitrator& arbitrator, double fixed_priority);
  /// Declare that this module may raise `target`'s priority on `arbitrator` by `increment` (finite,
  /// positive) and get the handle that does it. The target must already compete on the arbitrator
  /// (a module raising itself: after its competes()); otherwise DeclarationError.
  Raise raises(Arbitrator& arbitrator, const Module& target, double increment, std::string why = {});

  // --- run time -----------------------------------------------------------------------------------
  Status request(Arbitrator& arbitrator) noexcept { return arbitrator.request(id_); }
  Status release(Arbitrator& arbitrator) noexcept { return arbitrator.release(id_); }
  bool owns(const Arbitrator& arbitrator) const noexcept { return arbitrator.owns(id_); }
  /// Nominal time of the current cycle, s since the process started.
  double now() const noexcept { return process_->now(); }
  std::int64_t nowNs() const noexcept { return process_->nowNs(); }

  // --- the declaration, for inspection ------------------------------------------------------------
  const std::vector<Thread*>& threads() const noexcept { return threads_; }
  const std::vector<Fsa*>& fsas() const noexcept { return fsas_; }
  const std::vector<const WireBase*>& readsWires() const noexcept { return reads_; }
  const std::vector<const WireBase*>& writesWires() const noexcept { return writes_; }
  struct Priority {
    const Arbitrator* arbitrator;
    double fixed;
  };
  const std::vector<Priority>& priorities() const noexcept { return priorities_; }
  /// The raises this module declared, in declaration order (with their run-time counts).
  const std::vector<std::unique_ptr<RaiseDeclaration>>& raiseDeclarations() const noexcept { return raises_; }

 protected:
  /// Only from a constructor run by Process::add (throws DeclarationError otherwise, or if the
  /// name is empty or taken).
  Module(Process& process, std::string name);

 private:
  friend class Process;
  void checkDeclaring(const char* what) const;
  std::size_t declareWriter(WireBase& wire);
  void declareReader(WireBase& wire);

  Process* process_;
  std::string name_;
  ModuleId id_;
  std::vector<std::unique_ptr<Thread>> owned_threads_;
  std::vector<std::unique_ptr<Fsa>> owned_fsas_;
  std::vector<Thread*> threads_;
  std::vector<Fsa*> fsas_;
  std::vector<const WireBase*> reads_;
  std::vector<const WireBase*> writes_;
  std::vector<Priority> priorities_;
  std::vector<std::unique_ptr<RaiseDeclaration>> raises_;
};

template <typename T>
Writer<T> Module::writes(Wire<T>& wire) {
  const std::size_t slot = declareWriter(wire);
  return Writer<T>(&wire, id_, slot);
}

template <typename T>
Reader<T> Module::reads(Wire<T>& wire) {
  declareReader(wire);
  return Reader<T>(&wire);
}

template <typename M, typename... Args>
M& Process::add(Args&&... args) {
  static_assert(std::is_base_of_v<Module, M>, "Process::add<M>: M must derive from slate::Module");
  if (started_) throw DeclarationError("cannot add a module after the process started");
  if (broken_) throw DeclarationError("a module constructor failed earlier; this process cannot be used");
  ++constructing_modules_;
  std::unique_ptr<M> m;
  try {
    m = std::make_unique<M>(*this, std::forward<Args>(args)...);
  } catch (...) {
    --constructing_modules_;
    broken_ = true;  // the failed module may have registered objects; the process is unusable
    throw;
  }
  --constructing_modules_;
  M& ref = *m;
  modules_[m->id()].reset(m.release());
  return ref;
}

}  // namespace domo::slate
