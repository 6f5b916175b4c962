// Bad declarations fail at declaration (or at start) with a clear message: duplicate names, a wire
// with several writers and no arbitrator, NaN priorities, periods that are not multiples of the
// quantum, and more.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "domo/slate/manual_skill.hpp"
#include "domo/slate/module.hpp"
#include "test_modules.hpp"

namespace domo::slate {
namespace {

using test::Open;

// Expect `f` to throw a DeclarationError whose message contains every fragment.
template <typename F>
void expectDeclarationError(F&& f, std::initializer_list<const char*> fragments) {
  try {
    f();
    ADD_FAILURE() << "no DeclarationError thrown";
  } catch (const DeclarationError& e) {
    const std::string what = e.what();
    for (const char* frag : fragments) EXPECT_NE(what.find(frag), std::string::npos) << "message: " << what;
  }
}

TEST(Declaration, DuplicateNamesInTheGlobalNamespace) {
  SteppedClock clock;
  Process p(clock);
  p.wire<int>("Wire:Motors");
  expectDeclarationError([&] { p.wire<double>("Wire:Motors"); }, {"duplicate name", "wire", "Wire:Motors"});
  expectDeclarationError([&] { p.arbitrator("Wire:Motors"); }, {"duplicate name", "arbitrator"});
  p.monostable("seen", 100);
  expectDeclarationError([&] { p.monostable("seen", 100); }, {"duplicate name", "monostable", "seen"});
  p.add<Open>("M");
  expectDeclarationError([&] { p.add<Open>("M"); }, {"duplicate name", "module", "'M'"});
}

TEST(Declaration, DuplicateThreadFsaAndStateNames) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  m.addThread("t", 10, [] {});
  expectDeclarationError([&] { m.addThread("t", 10, [] {}); }, {"module 'M'", "duplicate thread name 't'"});
  Fsa& f = m.addFsa("f", 10);
  expectDeclarationError([&] { m.addFsa("f", 10); }, {"duplicate FSA name 'f'"});
  expectDeclarationError([&] { m.addThread("f", 10, [] {}); }, {"already an FSA"});
  f.addState("A", [] { return Fsa::kStay; });
  expectDeclarationError([&] { f.addState("A", [] { return Fsa::kStay; }); }, {"FSA 'f'", "duplicate state name 'A'"});
}

TEST(Declaration, SeveralWritersWithoutAnArbitrator) {
  SteppedClock clock;
  Process p(clock);
  Wire<int>& w = p.wire<int>("x");
  auto& a = p.add<Open>("A");
  auto& b = p.add<Open>("B");
  a.writes(w);
  expectDeclarationError([&] { b.writes(w); }, {"wire 'x'", "writer 'A'", "'B'", "needs an arbitrator"});
}

TEST(Declaration, ArbitratedWriterWithoutPriorityFailsAtStart) {
  SteppedClock clock;
  Process p(clock);
  Arbitrator& arb = p.arbitrator("Arb");
  Wire<int>& w = p.wire<int>("x", arb);
  auto& a = p.add<Open>("A");
  a.writes(w);
  expectDeclarationError([&] { p.start(); }, {"module 'A'", "wire 'x'", "arbitrator 'Arb'", "no priority"});
}

TEST(Declaration, NonFinitePriorities) {
  SteppedClock clock;
  Process p(clock);
  Arbitrator& arb = p.arbitrator("MotorArb");
  auto& m = p.add<Open>("SeekLight");
  expectDeclarationError([&] { m.competes(arb, std::numeric_limits<double>::quiet_NaN()); },
                         {"module 'SeekLight'", "arbitrator 'MotorArb'", "NaN"});
  expectDeclarationError([&] { m.competes(arb, -std::numeric_limits<double>::infinity()); }, {"infinite"});
  m.competes(arb, 1.0);
  expectDeclarationError([&] { m.competes(arb, 2.0); }, {"twice"});
}

TEST(Declaration, PeriodsAndTimesMustBeMultiplesOfTheQuantum) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  expectDeclarationError([&] { m.addThread("t", 15, [] {}); },
                         {"'M.t'", "period 15 ms", "not a multiple of the 10 ms quantum"});
  expectDeclarationError([&] { m.addThread("u", 0, [] {}); }, {"'M.u'", "must be positive"});
  expectDeclarationError([&] { m.addFsa("f", 25); }, {"'M.f'", "25 ms"});
  expectDeclarationError([&] { p.monostable("mono", 55); }, {"monostable 'mono'", "55 ms", "quantum"});
  expectDeclarationError([&] { p.arbitrator("arb", 1005); }, {"arbitrator 'arb'", "hysteresis 1005 ms"});
  expectDeclarationError([&] { p.arbitrator("arb2", -10); }, {"negative"});
  Fsa& f = m.addFsa("g", 10);
  const auto a = f.addState("A", [] { return Fsa::kStay; });
  const auto b = f.addState("B", [] { return Fsa::kStay; });
  expectDeclarationError([&] { f.setTimeout(a, 33, b); }, {"FSA 'g'", "state 'A'", "33 ms"});
  expectDeclarationError([&] { f.setTimeout(a, 30, 7); }, {"unknown state"});
  expectDeclarationError([&] { Process bad(clock, ProcessParams{"p", 0}); }, {"quantum"});
}

TEST(Declaration, FsaNeedsAResourceItsModuleCompetesFor) {
  SteppedClock clock;
  Process p(clock);
  Arbitrator& arm = p.arbitrator("LeftArm");
  auto& m = p.add<Open>("Reach");
  Fsa& f = m.addFsa("f", 10);
  f.addState("Idle", [] { return Fsa::kStay; });
  f.needs(arm);
  expectDeclarationError([&] { p.start(); }, {"FSA 'f'", "needs 'LeftArm'", "no priority"});
}

TEST(Declaration, FsaWithoutStatesFailsAtStart) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  m.addFsa("empty", 10);
  expectDeclarationError([&] { p.start(); }, {"FSA 'empty' has no states"});
}

TEST(Declaration, NothingCanBeDeclaredAfterStart) {
  SteppedClock clock;
  Process p(clock);
  Wire<int>& w = p.wire<int>("x");
  auto& m = p.add<Open>("M");
  p.start();
  expectDeclarationError([&] { p.wire<int>("y"); }, {"after the process started"});
  expectDeclarationError([&] { m.addThread("t", 10, [] {}); }, {"module 'M'", "after the process started"});
  expectDeclarationError([&] { m.writes(w); }, {"after the process started"});
  expectDeclarationError([&] { p.add<Open>("N"); }, {"after the process started"});
}

TEST(Declaration, ModulesMustBeCreatedByTheProcess) {
  SteppedClock clock;
  Process p(clock);
  expectDeclarationError([&] { Open m(p, "Loose"); }, {"module 'Loose'", "Process::add"});
}

TEST(Declaration, LookupsNameTheMissingObject) {
  SteppedClock clock;
  Process p(clock);
  p.wire<int>("x");
  expectDeclarationError([&] { p.findWire<int>("y"); }, {"wire 'y'", "not declared"});
  expectDeclarationError([&] { p.findWire<double>("x"); }, {"wire 'x'", "another value type"});
  expectDeclarationError([&] { p.findArbitrator("A"); }, {"arbitrator 'A'"});
  expectDeclarationError([&] { p.findModule("M"); }, {"module 'M'"});
  EXPECT_EQ(&p.findWire<int>("x"), &p.findWire<int>("x"));
}

class BadSkill : public ManualSkill {
 public:
  BadSkill(Process& p, ManualSkillParams params) : ManualSkill(p, "BadSkill", params) {}
  bool ready() override { return true; }
  StageResult control() override { return StageResult::done(); }
};

TEST(Declaration, ManualSkillParamsAreChecked) {
  SteppedClock clock;
  {
    Process p(clock);
    ManualSkillParams params;
    params.on_readiness_lost[static_cast<std::size_t>(Stage::detect)] = Stage::control;
    expectDeclarationError([&] { p.add<BadSkill>(params); },
                           {"manual skill 'BadSkill'", "Detect", "forward", "Control"});
  }
  {
    Process p(clock);
    ManualSkillParams params;
    params.timeout_ms[static_cast<std::size_t>(Stage::control)] = 1234;
    expectDeclarationError([&] { p.add<BadSkill>(params); }, {"state 'Control'", "1234 ms"});
    // The failed module leaves the process unusable, and it says so.
    expectDeclarationError([&] { p.start(); }, {"module constructor failed"});
  }
}

}  // namespace
}  // namespace domo::slate
