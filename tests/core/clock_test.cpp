#include "domo/core/clock.hpp"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

namespace domo {
namespace {

class Recorder final : public Steppable {
 public:
  void advance(std::int64_t t_ns, std::int64_t dt_ns) noexcept override { steps.emplace_back(t_ns, dt_ns); }
  std::vector<std::pair<std::int64_t, std::int64_t>> steps;
};

TEST(Clock, SteppedClockAdvancesAndStepsAttachedModelsInOrder) {
  SteppedClock clock(msToNs(5));
  Recorder a, b;
  clock.attach(a);
  clock.attach(b);
  EXPECT_THROW(clock.attach(a), std::invalid_argument);
  EXPECT_TRUE(clock.simulated());
  EXPECT_EQ(clock.nowNs(), msToNs(5));
  clock.sleepUntilNs(msToNs(15));  // one 10 ms step
  clock.sleepUntilNs(msToNs(15));  // already there: nothing
  clock.sleepUntilNs(msToNs(10));  // in the past: nothing
  clock.advanceNs(msToNs(10));
  clock.advanceNs(0);
  clock.advanceNs(-3);
  EXPECT_EQ(clock.nowNs(), msToNs(25));
  EXPECT_DOUBLE_EQ(clock.now(), 0.025);
  const std::vector<std::pair<std::int64_t, std::int64_t>> expected = {{msToNs(5), msToNs(10)},
                                                                       {msToNs(15), msToNs(10)}};
  EXPECT_EQ(a.steps, expected);
  EXPECT_EQ(b.steps, expected);
  clock.detach(a);
  clock.advanceNs(1);
  EXPECT_EQ(a.steps.size(), 2u);
  EXPECT_EQ(b.steps.size(), 3u);
  EXPECT_EQ(clock.attachedCount(), 1u);
}

TEST(Clock, QuantaAddUpExactly) {
  SteppedClock clock;
  for (int i = 0; i < 100; ++i) clock.advanceNs(msToNs(10));
  EXPECT_EQ(clock.nowNs(), kNanosecondsPerSecond);
  EXPECT_EQ(clock.now(), 1.0);
}

TEST(Clock, WallClockIsMonotonicAndSleepsUntilTheTarget) {
  WallClock clock;
  EXPECT_FALSE(clock.simulated());
  const std::int64_t t0 = clock.nowNs();
  EXPECT_GE(t0, 0);
  clock.sleepUntilNs(t0 + msToNs(20));
  const std::int64_t t1 = clock.nowNs();
  EXPECT_GE(t1, t0 + msToNs(20));
  clock.sleepUntilNs(t0);  // in the past: returns at once
  EXPECT_LT(clock.nowNs() - t1, msToNs(20));
}

TEST(Clock, Conversions) {
  EXPECT_EQ(msToNs(1000), kNanosecondsPerSecond);
  EXPECT_DOUBLE_EQ(nsToMilliseconds(2500000), 2.5);
  EXPECT_DOUBLE_EQ(nsToSeconds(1500000000), 1.5);
}

}  // namespace
}  // namespace domo
