#include "domo/slate/process.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "domo/slate/local_transport.hpp"

namespace domo::slate {

Process::Process(Clock& clock, ProcessParams params, Transport* transport)
    : clock_(clock), params_(std::move(params)), transport_(transport), scheduler_(params_.quantum_ms) {
  if (!transport_) {
    own_transport_ = std::make_unique<LocalTransport>();
    transport_ = own_transport_.get();
  }
  cycle_.quantum_ns = scheduler_.quantumNs();
}

Process::~Process() {
  // Modules own threads and FSAs that the scheduler points to; destroy them first, then the wires
  // they reference.
  modules_.clear();
}

void Process::checkDeclarable(const char* what, const std::string& name) const {
  if (started_)
    throw DeclarationError(std::string("cannot declare ") + what + " '" + name + "' after the process started");
  if (broken_) throw DeclarationError("a module constructor failed earlier; this process cannot be used");
  if (name.empty()) throw DeclarationError(std::string("a ") + what + " needs a name");
}

void Process::claimName(const char* what, const std::string& name) {
  checkDeclarable(what, name);
  if (std::find(names_.begin(), names_.end(), name) != names_.end()) {
    throw DeclarationError(std::string("duplicate name: ") + what + " '" + name + "' is already declared in process '" +
                           params_.name + "'");
  }
  names_.push_back(name);
}

void Process::claimPort(bool output, const std::string& topic) {
  checkDeclarable(output ? "an output port" : "an input port", topic);
  for (const auto& p : ports_) {
    if (p->topic() == topic && p->isOutput() == output) {
      throw DeclarationError(std::string("duplicate name: ") + (output ? "output" : "input") + " port '" + topic +
                             "' is already declared in process '" + params_.name + "'");
    }
  }
}

Arbitrator& Process::arbitrator(std::string name, int hysteresis_ms) {
  claimName("arbitrator", name);
  if (arbitrators_.size() >= std::numeric_limits<std::uint16_t>::max()) throw DeclarationError("too many arbitrators");
  arbitrators_.emplace_back(new Arbitrator(std::move(name), hysteresis_ms, scheduler_.quantumNs(),
                                           static_cast<std::uint16_t>(arbitrators_.size())));
  return *arbitrators_.back();
}

Monostable& Process::monostable(std::string name, int duration_ms) {
  claimName("monostable", name);
  if (duration_ms <= 0) {
    throw DeclarationError("monostable '" + name + "': time value " + std::to_string(duration_ms) +
                           " ms must be positive");
  }
  if (duration_ms % params_.quantum_ms != 0) {
    throw DeclarationError("monostable '" + name + "': time value " + std::to_string(duration_ms) +
                           " ms is not a multiple of the " + std::to_string(params_.quantum_ms) + " ms quantum");
  }
  monostables_.emplace_back(new Monostable(std::move(name), duration_ms));
  return *monostables_.back();
}

void Process::addCycleHook(CycleHook& hook) {
  if (started_) throw DeclarationError("cannot add a cycle hook after the process started");
  hooks_.push_back(&hook);
}

void Process::registerModule(Module& m) {
  claimName("module", m.name());
  if (modules_.size() >= kNoModule) throw DeclarationError("too many modules");
  m.id_ = static_cast<ModuleId>(modules_.size());
  modules_.emplace_back(nullptr);  // Process::add stores the module here once it is constructed
}

std::size_t Process::schedule(Schedulable& object, int period_ms, std::string full_name) {
  return scheduler_.add(object, period_ms, std::move(full_name));
}

std::uint16_t Process::registerFsa(Fsa* fsa) {
  if (fsas_.size() >= std::numeric_limits<std::uint16_t>::max()) throw DeclarationError("too many FSAs");
  fsas_.push_back(fsa);
  return static_cast<std::uint16_t>(fsas_.size() - 1);
}

const std::string& Process::moduleName(ModuleId id) const {
  static const std::string none = "(none)";
  if (id >= modules_.size() || !modules_[id]) return none;
  return modules_[id]->name();
}

void Process::throwLookup(const char* what, std::string_view name, const char* problem) const {
  throw DeclarationError(std::string(what) + " '" + std::string(name) + "' " + problem + " in process '" +
                         params_.name + "'");
}

WireBase* Process::lookupWire(std::string_view name) const {
  for (const auto& w : wires_) {
    if (w->name() == name) return w.get();
  }
  return nullptr;
}

Arbitrator& Process::findArbitrator(std::string_view name) {
  for (auto& a : arbitrators_) {
    if (a->name() == name) return *a;
  }
  throwLookup("arbitrator", name, "is not declared");
}

Monostable& Process::findMonostable(std::string_view name) {
  for (auto& m : monostables_) {
    if (m->name() == name) return *m;
  }
  throwLookup("monostable", name, "is not declared");
}

Module& Process::findModule(std::string_view name) {
  for (auto& m : modules_) {
    if (m && m->name() == name) return *m;
  }
  throwLookup("module", name, "is not declared");
}

void Process::start() {
  if (started_) return;
  if (broken_) throw DeclarationError("a module constructor failed earlier; this process cannot start");
  if (constructing_modules_ > 0) throw DeclarationError("start() called while a module is being constructed");
  // Every arbitrated wire's writers must compete on its arbitrator.
  for (const auto& w : wires_) {
    if (!w->arbitrator()) continue;
    for (ModuleId m : w->writers()) {
      if (!w->arbitrator()->competes(m)) {
        throw DeclarationError("module '" + moduleName(m) + "' writes wire '" + w->name() +
                               "' governed by arbitrator '" + w->arbitrator()->name() +
                               "' but declares no priority on it (Module::competes)");
      }
    }
  }
  for (const Fsa* f : fsas_) f->validate();
  for (auto& w : wires_) w->finalize(modules_.size());
  for (auto& a : arbitrators_) a->finalize(modules_.size());
  trace_.reserve(params_.trace_capacity);
  scheduler_.start(clock_);
  cycle_.index = -1;
  cycle_.time_ns = scheduler_.epochNs();  // now() is 0 until the first cycle
  cycle_.started_ns = scheduler_.epochNs();
  started_ = true;
}

void Process::commit() noexcept {
  // §5.2.1: arbitration at the end of the cycle (increments revert), then the wires publish what
  // was written this cycle, then monostables count down one quantum.
  for (auto& a : arbitrators_) a->arbitrate(cycle_, trace_);
  for (auto& w : wires_) w->commit(cycle_);
  for (auto& m : monostables_) m->decrement(cycle_.quantum_ns);
}

void Process::runCycle() {
  if (!started_) start();
  const std::int64_t skipped = scheduler_.beginCycle(clock_, cycle_);
  if (skipped > 0) {
    // Quanta that passed without a cycle still count down the monostables.
    for (auto& m : monostables_) m->decrement(skipped * cycle_.quantum_ns);
  }
  for (CycleHook* h : hooks_) h->beginCycle(cycle_);
  scheduler_.runDue(cycle_, clock_, params_.profile_objects, [this](std::size_t entry) noexcept {
    ++faults_;
    TraceEvent e;
    e.kind = TraceKind::fault;
    e.subject = static_cast<std::uint16_t>(std::min<std::size_t>(entry, 0xFFFF));
    e.cycle = cycle_.index;
    e.time_ns = cycle_.time_ns;
    trace_.record(e);
  });
  commit();
  for (CycleHook* h : hooks_) h->endCycle(cycle_);
  const std::int64_t overrun = scheduler_.endCycle(clock_, cycle_);
  if (overrun > 0) {
    TraceEvent e;
    e.kind = TraceKind::overrun;
    e.cycle = cycle_.index;
    e.time_ns = cycle_.time_ns;
    e.value = static_cast<double>(overrun);
    trace_.record(e);
  }
}

void Process::runCycles(std::int64_t n) {
  for (std::int64_t i = 0; i < n; ++i) {
    runCycle();
    if (trace_sink_) drainTrace(*trace_sink_);
    clock_.sleepUntilNs(scheduler_.nextCycleNs(cycle_));
  }
}

void Process::runFor(double seconds) {
  if (!(seconds > 0.0)) return;
  if (!started_) start();
  const auto n = static_cast<std::int64_t>(std::llround(seconds * 1e9 / static_cast<double>(scheduler_.quantumNs())));
  runCycles(n);
}

bool Process::runUntil(const std::function<bool()>& pred, std::int64_t max_cycles) {
  for (std::int64_t i = 0; i < max_cycles; ++i) {
    runCycle();
    if (trace_sink_) drainTrace(*trace_sink_);
    const bool done = pred();
    clock_.sleepUntilNs(scheduler_.nextCycleNs(cycle_));
    if (done) return true;
  }
  return false;
}

}  // namespace domo::slate
