#pragma once
// A process exercising every Slate object at once — threads at several periods, FSAs with timeouts
// and resources, arbitrated and single-writer wires, monostables, ports and a manual skill — whose
// inputs come from a seeded random stream. Used by the determinism and allocation tests.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "domo/core/random.hpp"
#include "domo/slate/manual_skill.hpp"
#include "domo/slate/module.hpp"

namespace domo::slate::test {

struct Sense {
  double level = 0.0;
  std::int64_t cycle = 0;
};

class Sensor : public Module {
 public:
  Sensor(Process& p, std::string name, Rng& rng, Wire<double>& out, OutPort<Sense>& port, Monostable& seen)
      : Module(p, std::move(name)), rng_(rng), out_(writes(out)), port_(port), seen_(seen) {
    addThread("sample", 10, [this] {
      const double v = rng_.uniform();
      out_.write(v);
      if (v > 0.8) seen_.trigger();
      port_.send(Sense{v, process().cycle().index}, process().nowNs());
    });
  }

 private:
  Rng& rng_;
  Writer<double> out_;
  OutPort<Sense>& port_;
  Monostable& seen_;
};

class Actor : public Module {
 public:
  Actor(Process& p, std::string name, double priority, Wire<double>& level, Wire<std::array<double, 3>>& cmd,
        Arbitrator& arb, InPort<Sense>* port)
      : Module(p, std::move(name)), level_(reads(level)), cmd_(writes(cmd)), arb_(arb), port_(port) {
    competes(arb, priority);
    boost_ = raises(arb, *this, 1.5, "busy");
    addThread("act", 20, [this] {
      const double l = *level_;
      cmd_.write({l, 2 * l, 3 * l});
      if (l > 0.6) boost_.raise();
      if (port_) {
        Sense s;
        while (port_->receive(s)) received += s.level;
      }
    });
    Fsa& f = addFsa("mode", 10);
    const auto idle = f.addState("Idle", [this] {
      request(arb_);
      return *level_ > 0.5 ? Fsa::StateId(1) : Fsa::kStay;
    });
    const auto busy = f.addState("Busy", [this] { return *level_ < 0.1 ? Fsa::StateId(2) : Fsa::kStay; });
    const auto rest = f.addState("Rest", [] { return Fsa::kStay; });
    f.setTimeout(busy, 80, rest);
    f.setTimeout(rest, 40, idle);
    f.needs(arb);
  }
  double received = 0.0;

 private:
  Reader<double> level_;
  Writer<std::array<double, 3>> cmd_;
  Arbitrator& arb_;
  Raise boost_;  // itself, when the level is high
  InPort<Sense>* port_;
};

class Skill : public ManualSkill {
 public:
  Skill(Process& p, Rng& rng, Arbitrator& arb, Wire<std::array<double, 3>>& cmd, Monostable& seen)
      : ManualSkill(p, "Skill", params()), rng_(rng), cmd_(writes(cmd)), seen_(seen) {
    needs(arb, 1.8);
  }
  bool ready() override { return seen_.active(); }
  StageResult detect() override { return rng_.uniform() < 0.5 ? StageResult::done() : StageResult::running(); }
  StageResult control() override {
    cmd_.write({-1.0, -1.0, -1.0});
    return rng_.uniform() < 0.2 ? StageResult::done() : StageResult::running();
  }

 private:
  static ManualSkillParams params() {
    ManualSkillParams p;
    p.timeout_ms[static_cast<std::size_t>(Stage::control)] = 300;
    return p;
  }
  Rng& rng_;
  Writer<std::array<double, 3>> cmd_;
  Monostable& seen_;
};

struct BusyProcess {
  explicit BusyProcess(std::uint64_t seed, Clock& clock, ProcessParams params = {}) : rng(seed), p(clock, params) {
    Arbitrator& arb = p.arbitrator("ArmArb", 50);
    Wire<std::array<double, 3>>& cmd = p.wire<std::array<double, 3>>("ArmCommand", arb);
    Monostable& seen = p.monostable("Seen", 200);
    OutPort<Sense>& out = p.outPort<Sense>("/busy/sense");
    InPort<Sense>& in = p.inPort<Sense>("/busy/sense", 64);
    for (int i = 0; i < 4; ++i) {
      Wire<double>& level = p.wire<double>("Level" + std::to_string(i));
      if (i == 0) {
        p.add<Sensor>("Sensor0", rng, level, out, seen);
      } else {
        p.add<Sensor>("Sensor" + std::to_string(i), rng, level, p.outPort<Sense>("/busy/sense" + std::to_string(i)),
                      seen);
      }
      p.add<Actor>("Actor" + std::to_string(i), 1.0 + 0.25 * i, level, cmd, arb, i == 0 ? &in : nullptr);
    }
    p.add<Skill>(rng, arb, cmd, seen);
  }
  Rng rng;
  Process p;
};

}  // namespace domo::slate::test
