// Monostables, thesis §5.2.1: a trigger resets the value to its time; the scheduler decrements it
// by the quantum every cycle until it is zero.
#include "domo/slate/monostable.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "domo/slate/module.hpp"
#include "test_modules.hpp"

namespace domo::slate {
namespace {

using test::Open;

TEST(Monostable, ActiveForItsTimeValueAfterATrigger) {
  SteppedClock clock;
  Process p(clock);
  Monostable& mono = p.monostable("seen", 50);
  auto& m = p.add<Open>("M");
  std::vector<bool> active;
  std::vector<double> remaining;
  m.addThread("t", 10, [&] {
    if (p.cycle().index == 2) mono.trigger();
    active.push_back(mono.active());
    remaining.push_back(mono.remainingMs());
  });
  p.runCycles(10);
  // Triggered in cycle 2 with 50 ms: active in cycles 2..6 (5 quanta = 50 ms), zero from cycle 7.
  const std::vector<bool> expected = {false, false, true, true, true, true, true, false, false, false};
  EXPECT_EQ(active, expected);
  EXPECT_EQ(remaining, (std::vector<double>{0, 0, 50, 40, 30, 20, 10, 0, 0, 0}));
  EXPECT_EQ(mono.triggers(), 1u);
}

TEST(Monostable, RetriggerResetsToTheTimeValue) {
  SteppedClock clock;
  Process p(clock);
  Monostable& mono = p.monostable("seen", 30);
  auto& m = p.add<Open>("M");
  std::vector<bool> active;
  m.addThread("t", 10, [&] {
    const auto k = p.cycle().index;
    if (k == 0 || k == 2) mono.trigger();
    active.push_back(mono.active());
  });
  p.runCycles(7);
  // Triggers at 0 and 2: active 0..4, inactive from 5.
  EXPECT_EQ(active, (std::vector<bool>{true, true, true, true, true, false, false}));
}

TEST(Monostable, SkippedQuantaCountDownToo) {
  SteppedClock clock;
  Process p(clock);
  Monostable& mono = p.monostable("seen", 100);
  auto& m = p.add<Open>("M");
  m.addThread("t", 10, [&] {
    if (p.cycle().index == 0) {
      mono.trigger();
      clock.advanceNs(msToNs(35));  // this update "takes" 35 ms: quanta 1 and 2 pass without a cycle
    }
  });
  p.runCycles(2);  // cycle 0, then the next cycle starts at 35 ms, in quantum 3
  EXPECT_EQ(p.cycle().index, 3);
  // 10 ms at the end of cycle 0, 20 ms for the skipped quanta 1-2, 10 ms at the end of cycle 3.
  EXPECT_EQ(mono.remainingNs(), msToNs(60));
}

}  // namespace
}  // namespace domo::slate
