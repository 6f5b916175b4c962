#pragma once
// Process: one Slate process (thesis §5.2.1, Fig. 5-2). It owns the scheduler and the explicit
// global namespace — wires, arbitrators, monostables and ports — and the modules created in it.
// There are no globals or singletons: everything a module shares is declared on its Process.
//
// Life cycle: declare (wires, arbitrators, monostables, ports, then modules with Process::add),
// start() (validates every declaration and preallocates), then run cycles. One cycle (the tick,
// runCycle): cycle hooks' beginCycle (e.g. the robot bridge reads the robot's state), the due
// threads and FSAs in declaration order, then the commit — arbitration (increments revert), wire
// publication, monostable decrement — and the hooks' endCycle (e.g. the owners' commands go to the
// robot). The tick does not allocate, lock or throw; exceptions from object bodies are caught and
// counted as faults.
//
// Time (docs/robot-interface.md): run loops (runCycles, runFor, runUntil) call
// clock.sleepUntilNs(next quantum) between cycles; with a SteppedClock that advances simulated time
// and steps the simulated robot by one quantum.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>
#include <vector>

#include "domo/core/clock.hpp"
#include "domo/slate/arbitrator.hpp"
#include "domo/slate/common.hpp"
#include "domo/slate/fsa.hpp"
#include "domo/slate/monostable.hpp"
#include "domo/slate/port.hpp"
#include "domo/slate/scheduler.hpp"
#include "domo/slate/thread.hpp"
#include "domo/slate/trace.hpp"
#include "domo/slate/wire.hpp"

namespace domo::slate {

class Module;
class LocalTransport;

struct ProcessParams {
  std::string name = "slate";         // process name, printed by inspection
  int quantum_ms = 10;                // scheduler time quantum, ms (§5.2.1: 10 ms)
  std::size_t trace_capacity = 4096;  // trace events buffered between drains (0 disables the trace)
  bool profile_objects = true;        // time every object (per-object lag from its actual start and
                                      // duration); false saves one clock read per object
};

/// Called by the process at the start and the end of every cycle (after the commit). Hooks must
/// not allocate, lock or throw.
class CycleHook {
 public:
  virtual ~CycleHook() = default;
  virtual void beginCycle(const CycleInfo& cycle) noexcept = 0;
  virtual void endCycle(const CycleInfo& cycle) noexcept = 0;
};

class Process {
 public:
  /// The clock must outlive the process. Ports use `transport` (a private LocalTransport if null).
  explicit Process(Clock& clock, ProcessParams params = {}, Transport* transport = nullptr);
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  // --- the global namespace (declarations; throw DeclarationError; not after start) -------------
  /// A single-writer wire.
  template <typename T>
  Wire<T>& wire(std::string name, T initial = T{});
  /// A wire governed by an arbitrator.
  template <typename T>
  Wire<T>& wire(std::string name, Arbitrator& arbitrator, T initial = T{});
  Arbitrator& arbitrator(std::string name, int hysteresis_ms = 0);
  Monostable& monostable(std::string name, int duration_ms);
  template <typename T, typename Codec = PortCodec<T>>
  OutPort<T, Codec>& outPort(std::string topic);
  template <typename T, typename Codec = PortCodec<T>>
  InPort<T, Codec>& inPort(std::string topic, std::size_t depth = 16);
  /// Create a module owned by the process: M(process, args...).
  template <typename M, typename... Args>
  M& add(Args&&... args);
  void addCycleHook(CycleHook& hook);

  // --- lookups by name (setup; throw DeclarationError if missing or of another type) ------------
  template <typename T>
  Wire<T>& findWire(std::string_view name);
  Arbitrator& findArbitrator(std::string_view name);
  Monostable& findMonostable(std::string_view name);
  Module& findModule(std::string_view name);

  // --- running ----------------------------------------------------------------------------------
  /// Validate the declarations (throws DeclarationError), preallocate, fix cycle 0 at clock.now().
  void start();
  bool started() const noexcept { return started_; }
  /// One cycle (the tick). Calls start() first if needed (which may throw); afterwards it never
  /// allocates, locks or throws.
  void runCycle();
  /// Run n cycles, sleeping (or stepping simulated time) to each next quantum; drains the trace to
  /// the sink after each cycle if one is set.
  void runCycles(std::int64_t n);
  /// Run the cycles of the next `seconds` of process time.
  void runFor(double seconds);
  /// Run until pred() is true after a cycle, or max_cycles ran. Returns true if pred() was met.
  bool runUntil(const std::function<bool()>& pred, std::int64_t max_cycles);

  // --- time -------------------------------------------------------------------------------------
  /// The current (or last) cycle.
  const CycleInfo& cycle() const noexcept { return cycle_; }
  /// Nominal time of the current cycle, seconds since start().
  double now() const noexcept { return nsToSeconds(cycle_.time_ns - scheduler_.epochNs()); }
  /// Nominal time of the current cycle, ns since start().
  std::int64_t nowNs() const noexcept { return cycle_.time_ns - scheduler_.epochNs(); }
  Clock& clock() noexcept { return clock_; }
  const Scheduler& scheduler() const noexcept { return scheduler_; }
  const ProcessParams& params() const noexcept { return params_; }
  Transport& transport() noexcept { return *transport_; }

  // --- inspection (allocate; call outside the tick) -----------------------------------------------
  /// Text dump of the live state: scheduler timing, modules with their threads and FSAs (state and
  /// time in state), wires (owner and value), arbitrators (owner, priorities), monostables, ports.
  std::string dump() const;
  /// The static wiring: per module its threads, FSAs, the wires it reads and writes, its fixed
  /// priorities and the raises it may make (like BehaviorTree.CPP port declarations).
  std::string wiring() const;
  /// The same graph in Graphviz dot: modules (boxes), arbitrators (hexagons), fixed priorities
  /// (module → arbitrator), raises (raiser → target, dashed, "+increment on arbitrator") and, with
  /// `wires`, single-writer wires (writer → reader).
  std::string wiringDot(bool wires = true) const;
  /// A Markdown table of every arbitrator's competitors: fixed priority and the declared raises.
  std::string priorityTable() const;
  /// Problems in the wiring that are legal but suspicious (a wire nobody reads or nobody writes, an
  /// arbitrator with no wire, ...), one message each.
  std::vector<std::string> checkWiring() const;
  /// Write the buffered trace events as JSON lines and clear the buffer. Returns the lines written.
  std::size_t drainTrace(std::ostream& out);
  std::string drainTrace();
  /// Where run loops drain the trace after each cycle (nullptr: keep buffering).
  void setTraceSink(std::ostream* sink) noexcept { trace_sink_ = sink; }
  const TraceBuffer& traceBuffer() const noexcept { return trace_; }

  // --- the namespace, for tools -------------------------------------------------------------------
  std::size_t moduleCount() const noexcept { return modules_.size(); }
  const Module& module(ModuleId id) const { return *modules_.at(id); }
  const std::string& moduleName(ModuleId id) const;
  const std::vector<std::unique_ptr<WireBase>>& wires() const noexcept { return wires_; }
  const std::vector<std::unique_ptr<Arbitrator>>& arbitrators() const noexcept { return arbitrators_; }
  const std::vector<std::unique_ptr<Monostable>>& monostables() const noexcept { return monostables_; }
  const std::vector<Fsa*>& fsas() const noexcept { return fsas_; }
  /// Faults (throwing updates) since start.
  std::uint64_t faults() const noexcept { return faults_; }

 private:
  friend class Module;

  void checkDeclarable(const char* what, const std::string& name) const;
  void claimName(const char* what, const std::string& name);
  void claimPort(bool output, const std::string& topic);
  void registerModule(Module& m);
  std::size_t schedule(Schedulable& object, int period_ms, std::string full_name);
  std::uint16_t registerFsa(Fsa* fsa);
  void commit() noexcept;
  [[noreturn]] void throwLookup(const char* what, std::string_view name, const char* problem) const;
  WireBase* lookupWire(std::string_view name) const;

  Clock& clock_;
  ProcessParams params_;
  std::unique_ptr<LocalTransport> own_transport_;
  Transport* transport_;
  Scheduler scheduler_;
  TraceBuffer trace_;
  CycleInfo cycle_;
  bool started_ = false;
  int constructing_modules_ = 0;    // Process::add calls in progress (modules may create modules)
  bool broken_ = false;             // a module constructor threw
  std::vector<std::string> names_;  // every name in the global namespace
  std::vector<std::unique_ptr<Module>> modules_;
  std::vector<std::unique_ptr<WireBase>> wires_;
  std::vector<std::unique_ptr<Arbitrator>> arbitrators_;
  std::vector<std::unique_ptr<Monostable>> monostables_;
  std::vector<std::unique_ptr<PortBase>> ports_;
  std::vector<Fsa*> fsas_;
  std::vector<CycleHook*> hooks_;
  std::ostream* trace_sink_ = nullptr;
  std::uint64_t faults_ = 0;
};

// --- templates ------------------------------------------------------------------------------------

template <typename T>
Wire<T>& Process::wire(std::string name, T initial) {
  claimName("wire", name);
  auto* w = new Wire<T>(std::move(name), static_cast<std::uint16_t>(wires_.size()), nullptr, std::move(initial));
  wires_.emplace_back(w);
  w->cycle_ = &cycle_;
  return *w;
}

template <typename T>
Wire<T>& Process::wire(std::string name, Arbitrator& arbitrator, T initial) {
  claimName("wire", name);
  auto* w = new Wire<T>(std::move(name), static_cast<std::uint16_t>(wires_.size()), &arbitrator, std::move(initial));
  wires_.emplace_back(w);
  w->cycle_ = &cycle_;
  return *w;
}

template <typename T, typename Codec>
OutPort<T, Codec>& Process::outPort(std::string topic) {
  claimPort(true, topic);
  auto* p = new OutPort<T, Codec>(*transport_, std::move(topic));
  ports_.emplace_back(p);
  return *p;
}

template <typename T, typename Codec>
InPort<T, Codec>& Process::inPort(std::string topic, std::size_t depth) {
  claimPort(false, topic);
  auto* p = new InPort<T, Codec>(*transport_, std::move(topic), depth);
  ports_.emplace_back(p);
  return *p;
}

template <typename T>
Wire<T>& Process::findWire(std::string_view name) {
  WireBase* w = lookupWire(name);
  if (!w) throwLookup("wire", name, "is not declared");
  auto* typed = dynamic_cast<Wire<T>*>(w);
  if (!typed) throwLookup("wire", name, "has another value type");
  return *typed;
}

}  // namespace domo::slate

#include "domo/slate/module.hpp"
