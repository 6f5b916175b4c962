// Arbitration, thesis §5.2.1: fixed priority per module, dynamic increments that revert every
// cycle, the highest priority owns the wire, and the hysteresis prevents rapid switching.
#include "domo/slate/arbitrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "domo/slate/module.hpp"
#include "test_modules.hpp"

namespace domo::slate {
namespace {

using test::Open;

struct Fixture {
  SteppedClock clock;
  Process p{clock};
  Arbitrator* arb = nullptr;
  Open* high = nullptr;
  Open* low = nullptr;
  std::vector<ModuleId> owners;   // owner after each cycle
  std::vector<double> low_boost;  // increment given to Low in cycle k (by index)

  explicit Fixture(int hysteresis_ms, double high_priority = 2.0, double low_priority = 1.0) {
    arb = &p.arbitrator("Arb", hysteresis_ms);
    Wire<int>& w = p.wire<int>("x", *arb);
    high = &p.add<Open>("High");
    low = &p.add<Open>("Low");
    high->competes(*arb, high_priority);
    low->competes(*arb, low_priority);
    Writer<int> hw = high->writes(w);
    Writer<int> lw = low->writes(w);
    const Raise boost = low->raises(*arb, *low, 1.0, "test boost");
    high->addThread("t", 10, [hw]() mutable { hw.write(2); });
    low->addThread("t", 10, [this, lw, boost]() mutable {
      lw.write(1);
      const auto k = static_cast<std::size_t>(p.cycle().index);
      if (k < low_boost.size() && low_boost[k] != 0.0) {
        EXPECT_EQ(boost.raiseBy(low_boost[k]), Status::ok);
      }
    });
  }
  void run(int cycles) {
    for (int i = 0; i < cycles; ++i) {
      p.runCycles(1);
      owners.push_back(arb->owner());
    }
  }
};

TEST(Arbitrator, HighestFixedPriorityOwnsTheWire) {
  Fixture f(0);
  f.run(3);
  for (ModuleId o : f.owners) EXPECT_EQ(o, f.high->id());
  EXPECT_EQ(f.arb->ownerChanges(), 1u);
  EXPECT_EQ(f.arb->lastPriority(f.high->id()), 2.0);
  EXPECT_EQ(f.arb->lastPriority(f.low->id()), 1.0);
}

TEST(Arbitrator, DynamicIncrementRevertsAfterOneCycle) {
  Fixture f(0);
  f.low_boost.assign(10, 0.0);
  f.low_boost[4] = 1.5;  // Low: 1 + 1.5 = 2.5 > 2 in cycle 4 only
  f.run(8);
  for (int k = 0; k < 8; ++k) {
    const ModuleId expected = k == 4 ? f.low->id() : f.high->id();
    EXPECT_EQ(f.owners[static_cast<std::size_t>(k)], expected) << "cycle " << k;
  }
  EXPECT_EQ(f.arb->involuntaryLosses(f.high->id()), 1u);
  EXPECT_EQ(f.arb->involuntaryLosses(f.low->id()), 1u);
  EXPECT_EQ(f.arb->lastPriority(f.low->id()), 1.0);  // reverted
}

TEST(Arbitrator, IncrementsWithinACycleAddUp) {
  SteppedClock clock;
  Process p(clock);
  Arbitrator& a = p.arbitrator("Arb");
  auto& hi = p.add<Open>("High");
  auto& lo = p.add<Open>("Low");
  hi.competes(a, 2.0);
  lo.competes(a, 1.0);
  int boosts = 0;  // increments of 0.6 given to Low by two threads in the same cycle
  const Raise raise_low = hi.raises(a, lo, 0.6);
  hi.addThread("boost1", 10, [&] {
    if (boosts >= 1) raise_low.raise();
  });
  hi.addThread("boost2", 10, [&] {
    if (boosts >= 2) raise_low.raise();
  });
  p.start();
  hi.request(a);
  lo.request(a);
  boosts = 1;  // 1.6 < 2
  p.runCycles(2);
  EXPECT_EQ(a.owner(), hi.id());
  EXPECT_DOUBLE_EQ(a.lastPriority(lo.id()), 1.6);
  boosts = 2;  // 2.2 > 2
  p.runCycles(1);
  EXPECT_EQ(a.owner(), lo.id());
  EXPECT_DOUBLE_EQ(a.lastPriority(lo.id()), 2.2);
  EXPECT_EQ(a.currentPriority(lo.id()), 1.0);  // reverted for the next cycle
  EXPECT_TRUE(a.wasRaised(lo.id()));
  EXPECT_FALSE(a.wasRaised(hi.id()));
  boosts = 0;
  p.runCycles(1);
  EXPECT_FALSE(a.wasRaised(lo.id()));
  EXPECT_FALSE(a.wasRaised(ModuleId(999)));  // not a candidate here
}

TEST(Arbitrator, HysteresisHoldsTheNewOwnerForItsDuration) {
  // 100 ms hysteresis = 10 quanta. High acquires the wire at t = 0 (held until 100 ms). Low is
  // boosted in cycle 15 only: it takes the wire at the end of cycle 15 (t = 150 ms) and High, the
  // higher priority again from cycle 16, gets it back only at the end of cycle 25 (250 ms).
  Fixture f(100);
  f.low_boost.assign(40, 0.0);
  f.low_boost[15] = 5.0;
  f.run(35);
  for (int k = 0; k < 35; ++k) {
    const ModuleId expected = (k >= 15 && k < 25) ? f.low->id() : f.high->id();
    EXPECT_EQ(f.owners[static_cast<std::size_t>(k)], expected) << "cycle " << k;
  }
  EXPECT_EQ(f.arb->ownerSinceNs(), msToNs(250));
}

TEST(Arbitrator, HysteresisAlsoHoldsTheFirstOwner) {
  // High acquires the wire at t = 0; Low, boosted from cycle 1 on, gets it only at cycle 10.
  Fixture f(100);
  f.low_boost.assign(30, 5.0);
  f.low_boost[0] = 0.0;
  f.run(12);
  for (int k = 0; k < 12; ++k) {
    const ModuleId expected = k < 10 ? f.high->id() : f.low->id();
    EXPECT_EQ(f.owners[static_cast<std::size_t>(k)], expected) << "cycle " << k;
  }
}

TEST(Arbitrator, WinningWithAnIncrementRenewsTheHold) {
  // 100 ms hysteresis. Low is boosted in cycles 15 and 22: granted at 15 (held until 250 ms), it
  // wins again with an increment at 22, which renews the hold until 320 ms: High regains it at 32.
  Fixture f(100);
  f.low_boost.assign(50, 0.0);
  f.low_boost[15] = 5.0;
  f.low_boost[22] = 5.0;
  f.run(40);
  for (int k = 0; k < 40; ++k) {
    const ModuleId expected = (k >= 15 && k < 32) ? f.low->id() : f.high->id();
    EXPECT_EQ(f.owners[static_cast<std::size_t>(k)], expected) << "cycle " << k;
  }
  EXPECT_EQ(f.arb->ownerChanges(), 3u);
}

TEST(Arbitrator, AnIncrementThatDoesNotWinDoesNotRenewTheHold) {
  // Low owns from cycle 15 (held until 250 ms); at cycle 22 its increment (0.5: 1.5 < 2) does not
  // make it the highest, so High regains the wire at cycle 25 as without it.
  Fixture f(100);
  f.low_boost.assign(50, 0.0);
  f.low_boost[15] = 5.0;
  f.low_boost[22] = 0.5;
  f.run(30);
  for (int k = 0; k < 30; ++k) {
    const ModuleId expected = (k >= 15 && k < 25) ? f.low->id() : f.high->id();
    EXPECT_EQ(f.owners[static_cast<std::size_t>(k)], expected) << "cycle " << k;
  }
}

TEST(Arbitrator, SustainedIncrementsKeepControl) {
  Fixture f(0);
  f.low_boost.assign(20, 0.0);
  for (int k = 3; k < 13; ++k) f.low_boost[static_cast<std::size_t>(k)] = 1.01;
  f.run(16);
  for (int k = 0; k < 16; ++k) {
    const ModuleId expected = (k >= 3 && k < 13) ? f.low->id() : f.high->id();
    EXPECT_EQ(f.owners[static_cast<std::size_t>(k)], expected) << "cycle " << k;
  }
  EXPECT_EQ(f.arb->ownerChanges(), 3u);
}

TEST(Arbitrator, ReleaseHandsTheWireToTheNextHighestAtOnceDespiteHysteresis) {
  SteppedClock clock;
  Process p(clock);
  Arbitrator& a = p.arbitrator("Arb", 1000);
  auto& hi = p.add<Open>("High");
  auto& lo = p.add<Open>("Low");
  hi.competes(a, 5.0);
  lo.competes(a, 1.0);
  p.start();
  hi.request(a);
  lo.request(a);
  p.runCycles(3);
  EXPECT_EQ(a.owner(), hi.id());
  hi.release(a);
  p.runCycles(1);
  EXPECT_EQ(a.owner(), lo.id());  // within the 1000 ms hysteresis: a release is not a switch by priority
  EXPECT_EQ(a.involuntaryLosses(hi.id()), 0u);
  lo.release(a);
  p.runCycles(1);
  EXPECT_EQ(a.owner(), kNoModule);
  const std::string trace = p.drainTrace();
  EXPECT_NE(trace.find("\"reason\":\"acquired\""), std::string::npos);
  EXPECT_NE(trace.find("\"from\":\"High\",\"to\":\"Low\",\"reason\":\"released\""), std::string::npos);
  EXPECT_NE(trace.find("\"from\":\"Low\",\"to\":null,\"reason\":\"released\""), std::string::npos);
}

TEST(Arbitrator, TiesKeepTheOwnerThenFavourTheEarlierDeclaration) {
  SteppedClock clock;
  Process p(clock);
  Arbitrator& a = p.arbitrator("Arb");
  auto& first = p.add<Open>("First");
  auto& second = p.add<Open>("Second");
  first.competes(a, 1.0);
  second.competes(a, 1.0);
  p.start();
  second.request(a);
  p.runCycles(1);
  EXPECT_EQ(a.owner(), second.id());  // the only requester
  first.request(a);
  p.runCycles(3);
  EXPECT_EQ(a.owner(), second.id());  // a tie keeps the owner
  second.release(a);
  p.runCycles(1);
  second.request(a);
  p.runCycles(1);
  EXPECT_EQ(a.owner(), first.id());
}

TEST(Arbitrator, RejectsNonFiniteIncrementsAndStrangers) {
  SteppedClock clock;
  Process p(clock);
  Arbitrator& a = p.arbitrator("Arb");
  auto& m = p.add<Open>("M");
  auto& stranger = p.add<Open>("Stranger");
  m.competes(a, 1.0);
  const Raise raise_m = stranger.raises(a, m, 0.5);
  // A stranger (no priority on the arbitrator) cannot even be declared as a raise's target.
  EXPECT_THROW(m.raises(a, stranger, 1.0), DeclarationError);
  const Raise unbound;
  p.start();
  EXPECT_EQ(raise_m.raiseBy(std::numeric_limits<double>::quiet_NaN()), Status::invalid_input);
  EXPECT_EQ(raise_m.raiseBy(std::numeric_limits<double>::infinity()), Status::invalid_input);
  EXPECT_EQ(unbound.raise(), Status::invalid_input);  // an empty handle reaches no arbitrator
  EXPECT_EQ(a.request(stranger.id()), Status::invalid_input);
  EXPECT_EQ(a.rejectedAdjustments(), 2u);
  EXPECT_EQ(raise_m.raise(), Status::ok);
  EXPECT_EQ(a.currentPriority(m.id()), 1.5);
  EXPECT_EQ(raise_m.declaration().performed, 1u);  // rejected raises are not counted
  EXPECT_TRUE(std::isnan(a.fixedPriority(stranger.id())));
}

}  // namespace
}  // namespace domo::slate
