// Inspection of a Slate process (thesis §5.2.1 "Tools"): the text dump of the live state, the
// static wiring, wiring checks and the JSON-lines trace. All of this allocates and runs outside the
// tick.
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "domo/slate/module.hpp"
#include "domo/slate/process.hpp"

namespace domo::slate {

namespace {

std::string ms(std::int64_t ns) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f ms", nsToMilliseconds(ns));
  return buf;
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void jsonString(std::ostream& os, std::string_view s) {
  os << '"';
  for (const char c : s) {
    switch (c) {
      case '"': os << "\\\""; break;
      case '\\': os << "\\\\"; break;
      case '\n': os << "\\n"; break;
      case '\t': os << "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          os << buf;
        } else {
          os << c;
        }
    }
  }
  os << '"';
}

// Times in seconds and ms: nanosecond resolution is 9 significant digits for up to a second; %.12g
// keeps ns over 1000 s and prints round values briefly (0.05, not 0.050000000000000003).
void jsonTime(std::ostream& os, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  os << buf;
}

// Priorities: exact round trip.
void jsonNumber(std::ostream& os, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  os << buf;
}

}  // namespace

std::string Process::dump() const {
  std::ostringstream os;
  const CycleStats& cs = scheduler_.cycleStats();
  os << "process " << params_.name << ": cycle " << cycle_.index << ", t = " << std::fixed << std::setprecision(3)
     << now() << " s, quantum " << params_.quantum_ms << " ms, " << (clock_.simulated() ? "stepped" : "wall")
     << " clock\n";
  os << "  cycles " << cs.cycles << ", overruns " << cs.overruns << " (last "
     << ms(cs.last_overrun_ns > 0 ? cs.last_overrun_ns : 0) << ", max " << ms(cs.max_overrun_ns) << "), start lag last "
     << ms(cs.last_start_lag_ns) << " max " << ms(cs.max_start_lag_ns) << ", skipped quanta " << cs.skipped_quanta
     << ", cycle time last " << ms(cs.last_duration_ns) << " max " << ms(cs.max_duration_ns) << ", faults " << faults_
     << "\n";
  for (const auto& m : modules_) {
    if (!m) continue;
    os << "module " << m->name() << "\n";
    for (const Thread* t : m->threads()) {
      const ObjectStats& s = scheduler_.stats(t->entry());
      os << "  thread " << t->name() << "  period " << t->periodMs() << " ms  runs " << s.runs << "  lag last "
         << ms(s.last_lag_ns) << " max " << ms(s.max_lag_ns) << "  missed " << s.missed << "  duration max "
         << ms(s.max_duration_ns);
      if (s.faults) os << "  faults " << s.faults;
      os << "\n";
    }
    for (const Fsa* f : m->fsas()) {
      os << "  fsa " << f->name() << "  period " << f->periodMs() << " ms  state " << f->currentName() << " for "
         << std::setprecision(3) << f->timeInState() << " s  transitions " << f->transitions() << "\n";
    }
    for (const Module::Priority& p : m->priorities()) {
      os << "  priority " << p.arbitrator->name() << " " << num(p.fixed) << "\n";
    }
    for (const auto& r : m->raiseDeclarations()) {
      os << "  raise " << moduleName(r->target) << " on " << r->arbitrator->name() << " performed " << r->performed
         << "\n";
    }
  }
  for (const auto& w : wires_) {
    std::ostringstream value;  // the value prints with the stream's default format
    w->printValue(value);
    os << "wire " << w->name() << " <" << w->typeName() << "> = " << value.str() << "  written by "
       << moduleName(w->publishedWriter()) << " in cycle " << w->writtenCycle();
    if (w->arbitrator()) os << "  arbitrator " << w->arbitrator()->name();
    os << "\n";
  }
  for (const auto& a : arbitrators_) {
    os << "arbitrator " << a->name() << "  hysteresis " << a->hysteresisMs() << " ms  owner " << moduleName(a->owner());
    if (a->ownerSinceNs() >= 0) {
      os << " since " << std::setprecision(3) << nsToSeconds(a->ownerSinceNs() - scheduler_.epochNs()) << " s";
    }
    os << "  changes " << a->ownerChanges() << "\n";
    for (std::size_t i = 0; i < a->candidateCount(); ++i) {
      const ModuleId m = a->candidateModule(i);
      os << "  " << moduleName(m) << "  fixed " << num(a->fixedPriority(m)) << "  last " << num(a->lastPriority(m))
         << "  now " << num(a->currentPriority(m)) << (a->requesting(m) ? "  requesting" : "")
         << (a->owns(m) ? "  OWNER" : "") << "\n";
    }
  }
  for (const auto& m : monostables_) {
    os << "monostable " << m->name() << "  " << m->durationMs() << " ms  remaining " << ms(m->remainingNs())
       << (m->active() ? "  active" : "") << "\n";
  }
  for (const auto& p : ports_) {
    os << (p->isOutput() ? "out port " : "in port ") << p->topic() << "  messages " << p->messages() << "  drops "
       << p->drops() << "\n";
  }
  return os.str();
}

std::string Process::wiring() const {
  std::ostringstream os;
  os << "process " << params_.name << " (quantum " << params_.quantum_ms << " ms)\n";
  for (const auto& m : modules_) {
    if (!m) continue;
    os << "module " << m->name() << "\n";
    for (const Thread* t : m->threads()) os << "  thread " << t->name() << " every " << t->periodMs() << " ms\n";
    for (const Fsa* f : m->fsas()) {
      os << "  fsa " << f->name() << " every " << f->periodMs() << " ms, idle " << f->stateName(f->idle())
         << ", states";
      for (std::size_t s = 0; s < f->stateCount(); ++s) {
        const auto id = static_cast<Fsa::StateId>(s);
        os << " " << f->stateName(id);
        if (f->timeoutMs(id) > 0) os << "(" << f->timeoutMs(id) << " ms -> " << f->stateName(f->timeoutNext(id)) << ")";
      }
      os << "\n";
    }
    for (const WireBase* w : m->readsWires()) os << "  reads " << w->name() << " <" << w->typeName() << ">\n";
    for (const WireBase* w : m->writesWires()) {
      os << "  writes " << w->name() << " <" << w->typeName() << ">";
      if (w->arbitrator()) os << " via " << w->arbitrator()->name();
      os << "\n";
    }
    for (const Module::Priority& p : m->priorities()) {
      os << "  priority " << num(p.fixed) << " on " << p.arbitrator->name() << "\n";
    }
    for (const auto& r : m->raiseDeclarations()) {
      os << "  raises " << moduleName(r->target) << " by " << num(r->increment) << " on " << r->arbitrator->name();
      if (!r->why.empty()) os << " (" << r->why << ")";
      os << "\n";
    }
  }
  for (const auto& a : arbitrators_) {
    os << "arbitrator " << a->name() << " (hysteresis " << a->hysteresisMs() << " ms) governs";
    for (const auto& w : wires_) {
      if (w->arbitrator() == a.get()) os << " " << w->name();
    }
    os << "\n";
  }
  for (const auto& m : monostables_) os << "monostable " << m->name() << " " << m->durationMs() << " ms\n";
  return os.str();
}

std::vector<std::string> Process::checkWiring() const {
  std::vector<std::string> issues;
  for (const auto& w : wires_) {
    if (w->writers().empty()) issues.push_back("wire '" + w->name() + "' has no writer");
    if (w->readers().empty()) issues.push_back("wire '" + w->name() + "' has no reader");
    if (w->arbitrator()) {
      for (ModuleId m : w->writers()) {
        if (!w->arbitrator()->competes(m)) {
          issues.push_back("module '" + moduleName(m) + "' writes '" + w->name() + "' but has no priority on '" +
                           w->arbitrator()->name() + "'");
        }
      }
    }
  }
  for (const auto& a : arbitrators_) {
    bool governs = false;
    for (const auto& w : wires_) governs |= (w->arbitrator() == a.get());
    if (!governs)
      issues.push_back("arbitrator '" + a->name() + "' governs no wire (it can still arbitrate a resource)");
    if (a->candidateCount() == 0) issues.push_back("arbitrator '" + a->name() + "' has no competing module");
  }
  return issues;
}

std::size_t Process::drainTrace(std::ostream& out) {
  std::size_t lines = 0;
  const std::int64_t epoch = scheduler_.epochNs();
  for (const TraceEvent& e : trace_.events()) {
    out << "{\"cycle\":" << e.cycle << ",\"t\":";
    jsonTime(out, nsToSeconds(e.time_ns - epoch));
    switch (e.kind) {
      case TraceKind::fsa_transition: {
        const Fsa* f = e.subject < fsas_.size() ? fsas_[e.subject] : nullptr;
        out << ",\"event\":\"fsa\",\"module\":";
        jsonString(out, f ? moduleName(f->module()) : "?");
        out << ",\"fsa\":";
        jsonString(out, f ? f->name() : "?");
        out << ",\"from\":";
        jsonString(out, f ? f->stateName(static_cast<Fsa::StateId>(e.from)) : "?");
        out << ",\"to\":";
        jsonString(out, f ? f->stateName(static_cast<Fsa::StateId>(e.to)) : "?");
        out << ",\"reason\":";
        jsonString(out, toString(static_cast<TransitionReason>(e.reason)));
        out << ",\"time_in_state\":";
        jsonTime(out, 1e-9 * e.value);
        break;
      }
      case TraceKind::ownership: {
        const Arbitrator* a = e.subject < arbitrators_.size() ? arbitrators_[e.subject].get() : nullptr;
        out << ",\"event\":\"ownership\",\"arbitrator\":";
        jsonString(out, a ? a->name() : "?");
        out << ",\"from\":";
        if (e.from < 0)
          out << "null";
        else
          jsonString(out, moduleName(static_cast<ModuleId>(e.from)));
        out << ",\"to\":";
        if (e.to < 0)
          out << "null";
        else
          jsonString(out, moduleName(static_cast<ModuleId>(e.to)));
        out << ",\"reason\":";
        jsonString(out, toString(static_cast<OwnershipReason>(e.reason)));
        out << ",\"priority\":";
        jsonNumber(out, e.value);
        break;
      }
      case TraceKind::overrun:
        out << ",\"event\":\"overrun\",\"lag_ms\":";
        jsonTime(out, 1e-6 * e.value);
        break;
      case TraceKind::fault:
        out << ",\"event\":\"fault\",\"object\":";
        jsonString(out, e.subject < scheduler_.size() ? scheduler_.name(e.subject) : "?");
        break;
    }
    out << "}\n";
    ++lines;
  }
  if (trace_.dropped() > 0) {
    out << "{\"cycle\":" << cycle_.index << ",\"event\":\"trace_dropped\",\"count\":" << trace_.dropped() << "}\n";
    ++lines;
  }
  trace_.clear();
  return lines;
}

std::string Process::drainTrace() {
  std::ostringstream os;
  drainTrace(os);
  return os.str();
}

}  // namespace domo::slate
