// Declared raises (§5.2.1's dynamic priority): a module states whose priority it may raise, on which
// arbitrator and by how much; the handle from that declaration is the only way to raise, a target
// that does not compete fails at Process::add, and the wiring prints every declared raise.
#include "domo/slate/raise.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "domo/slate/module.hpp"
#include "test_modules.hpp"

namespace domo::slate {
namespace {

using test::Open;

/// Raises `target` on `arbitrator` by 2 every cycle while `on`.
class Raiser : public Module {
 public:
  Raiser(Process& p, Arbitrator& arbitrator, const Module& target, const bool& on)
      : Module(p, "Raiser"), raise_(raises(arbitrator, target, 2.0, "test")) {
    addThread("raise", 10, [this, &on] {
      if (on) raise_.raise();
    });
  }

 private:
  Raise raise_;
};

TEST(Raise, TheDeclaredIncrementRaisesTheTargetForOneCycleAndIsCounted) {
  SteppedClock clock;
  Process p(clock);
  Arbitrator& a = p.arbitrator("Arb");
  auto& lo = p.add<Open>("Low");
  auto& hi = p.add<Open>("High");
  lo.competes(a, 1.0);
  hi.competes(a, 2.0);
  bool on = false;
  auto& raiser = p.add<Raiser>(a, lo, on);
  p.start();
  lo.request(a);
  hi.request(a);
  p.runCycles(1);
  EXPECT_EQ(a.owner(), hi.id());
  on = true;
  p.runCycles(1);
  EXPECT_EQ(a.owner(), lo.id());  // 1 + 2 = 3 > 2
  EXPECT_DOUBLE_EQ(a.lastPriority(lo.id()), 3.0);
  on = false;
  p.runCycles(1);
  EXPECT_EQ(a.owner(), hi.id());  // reverted
  ASSERT_EQ(raiser.raiseDeclarations().size(), 1u);
  EXPECT_EQ(raiser.raiseDeclarations()[0]->performed, 1u);
  EXPECT_EQ(raiser.raiseDeclarations()[0]->target, lo.id());
}

TEST(Raise, ATargetThatDoesNotCompeteFailsAtAdd) {
  SteppedClock clock;
  Process p(clock);
  Arbitrator& a = p.arbitrator("Arb");
  auto& bystander = p.add<Open>("Bystander");  // no priority on Arb
  const bool on = true;
  try {
    p.add<Raiser>(a, bystander, on);
    FAIL() << "expected a DeclarationError";
  } catch (const DeclarationError& e) {
    EXPECT_NE(std::string(e.what()).find("'Bystander' does not compete there"), std::string::npos) << e.what();
  }
}

TEST(Raise, IncrementsMustBeFiniteAndPositive) {
  SteppedClock clock;
  Process p(clock);
  Arbitrator& a = p.arbitrator("Arb");
  auto& m = p.add<Open>("M");
  m.competes(a, 1.0);
  EXPECT_THROW(m.raises(a, m, 0.0), DeclarationError);
  EXPECT_THROW(m.raises(a, m, -1.0), DeclarationError);
  EXPECT_THROW(m.raises(a, m, std::numeric_limits<double>::quiet_NaN()), DeclarationError);
  p.start();
  EXPECT_THROW(m.raises(a, m, 1.0), DeclarationError);  // not after start
}

TEST(Raise, TheWiringTheDotGraphAndThePriorityTableShowEveryRaise) {
  SteppedClock clock;
  Process p(clock, ProcessParams{"demo"});
  Arbitrator& a = p.arbitrator("Arb");
  auto& lo = p.add<Open>("Low");
  lo.competes(a, 1.0);
  const bool on = false;
  p.add<Raiser>(a, lo, on);
  const std::string w = p.wiring();
  EXPECT_NE(w.find("module Raiser\n  thread raise every 10 ms\n  raises Low by 2 on Arb (test)\n"), std::string::npos)
      << w;
  const std::string dot = p.wiringDot();
  EXPECT_NE(dot.find("\"m:Raiser\" -> \"m:Low\" [style=dashed"), std::string::npos) << dot;
  EXPECT_NE(dot.find("label=\"+2 on Arb\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("\"m:Low\" -> \"a:Arb\" [label=\"1\""), std::string::npos) << dot;
  const std::string table = p.priorityTable();
  EXPECT_NE(table.find("| Arb | Low | 1 | +2 by Raiser (test) |"), std::string::npos) << table;
}

}  // namespace
}  // namespace domo::slate
