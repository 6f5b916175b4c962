// The declared wiring as a Graphviz graph and as a priority table (Process::wiringDot,
// Process::priorityTable). Allocates; runs outside the tick.
#include <cstdio>
#include <sstream>
#include <string>

#include "domo/slate/module.hpp"
#include "domo/slate/process.hpp"

namespace domo::slate {

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string moduleNode(const Module& m) { return quoted("m:" + m.name()); }
std::string arbitratorNode(const Arbitrator& a) { return quoted("a:" + a.name()); }

}  // namespace

std::string Process::wiringDot(bool wires) const {
  std::ostringstream os;
  os << "digraph " << quoted(params_.name) << " {\n"
     << "  rankdir=LR;\n  node [fontname=\"Helvetica\", fontsize=10];\n  edge [fontname=\"Helvetica\", fontsize=8];\n";
  for (const auto& m : modules_) {
    if (m) os << "  " << moduleNode(*m) << " [shape=box, style=rounded, label=" << quoted(m->name()) << "];\n";
  }
  for (const auto& a : arbitrators_) {
    if (a->candidateCount() == 0) continue;  // declared but unused (e.g. the other arm's resources)
    os << "  " << arbitratorNode(*a)
       << " [shape=hexagon, style=filled, fillcolor=\"#eeeeee\", label=" << quoted(a->name()) << "];\n";
  }
  for (const auto& m : modules_) {
    if (!m) continue;
    for (const Module::Priority& p : m->priorities()) {
      os << "  " << moduleNode(*m) << " -> " << arbitratorNode(*p.arbitrator) << " [label=" << quoted(num(p.fixed))
         << ", color=\"#555555\"];\n";
    }
    for (const auto& r : m->raiseDeclarations()) {
      os << "  " << moduleNode(*m) << " -> " << moduleNode(*modules_[r->target])
         << " [style=dashed, color=\"#c0392b\", "
         << "fontcolor=\"#c0392b\", label=" << quoted("+" + num(r->increment) + " on " + r->arbitrator->name())
         << "];\n";
    }
  }
  if (wires) {
    for (const auto& w : wires_) {
      if (w->arbitrator() || w->writers().empty()) continue;
      const Module& writer = *modules_[w->writers().front()];
      for (ModuleId reader : w->readers()) {
        if (reader == writer.id()) continue;
        os << "  " << moduleNode(writer) << " -> " << moduleNode(*modules_[reader]) << " [color=\"#3b6ea5\", "
           << "fontcolor=\"#3b6ea5\", label=" << quoted(w->name()) << "];\n";
      }
    }
  }
  os << "}\n";
  return os.str();
}

std::string Process::priorityTable() const {
  std::ostringstream os;
  os << "| arbitrator | module | fixed priority | raised by |\n|---|---|---|---|\n";
  for (const auto& a : arbitrators_) {
    for (std::size_t i = 0; i < a->candidateCount(); ++i) {
      const ModuleId id = a->candidateModule(i);
      std::string raised;
      for (const auto& m : modules_) {
        if (!m) continue;
        for (const auto& r : m->raiseDeclarations()) {
          if (r->arbitrator != a.get() || r->target != id) continue;
          if (!raised.empty()) raised += "; ";
          raised += "+" + num(r->increment) + " by " + (m->id() == id ? std::string("itself") : m->name());
          if (!r->why.empty()) raised += " (" + r->why + ")";
        }
      }
      os << "| " << a->name() << " | " << moduleName(id) << " | " << num(a->fixedPriority(id)) << " | "
         << (raised.empty() ? "—" : raised) << " |\n";
    }
  }
  return os.str();
}

}  // namespace domo::slate
