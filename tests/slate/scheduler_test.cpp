// The scheduler, thesis §5.2.1: non-preemptive, 10 ms quanta, objects with periods in ms; when a
// cycle overruns, the lag is measured and reported per object and per cycle.
#include "domo/slate/scheduler.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "domo/slate/module.hpp"
#include "test_modules.hpp"

namespace domo::slate {
namespace {

using test::Open;

TEST(Scheduler, RunsEachObjectAtItsPeriodInDeclarationOrder) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  std::vector<std::pair<char, std::int64_t>> log;
  m.addThread("a", 10, [&] { log.emplace_back('a', p.cycle().index); });
  m.addThread("b", 30, [&] { log.emplace_back('b', p.cycle().index); });
  m.addThread("c", 20, [&] { log.emplace_back('c', p.cycle().index); });
  p.runCycles(7);
  const std::vector<std::pair<char, std::int64_t>> expected = {{'a', 0}, {'b', 0}, {'c', 0}, {'a', 1}, {'a', 2},
                                                               {'c', 2}, {'a', 3}, {'b', 3}, {'a', 4}, {'c', 4},
                                                               {'a', 5}, {'a', 6}, {'b', 6}, {'c', 6}};
  EXPECT_EQ(log, expected);
  const Scheduler& s = p.scheduler();
  EXPECT_EQ(s.stats(0).runs, 7u);
  EXPECT_EQ(s.stats(1).runs, 3u);
  EXPECT_EQ(s.stats(2).runs, 4u);
  EXPECT_EQ(s.cycleStats().cycles, 7u);
  EXPECT_EQ(s.cycleStats().overruns, 0u);
  EXPECT_EQ(s.stats(1).last_interval_ns, msToNs(30));
  EXPECT_EQ(clock.nowNs(), msToNs(70));  // runCycles stepped simulated time by 7 quanta
}

TEST(Scheduler, QuantumIsConfigurable) {
  SteppedClock clock;
  ProcessParams params;
  params.quantum_ms = 20;
  Process p(clock, params);
  auto& m = p.add<Open>("M");
  int n = 0;
  m.addThread("t", 20, [&] { ++n; });
  EXPECT_THROW(m.addThread("u", 10, [] {}), DeclarationError);
  p.runFor(1.0);
  EXPECT_EQ(n, 50);  // 50 Hz
  EXPECT_EQ(p.scheduler().cycleStats().cycles, 50u);
}

TEST(Scheduler, MeasuresAndReportsOverrunLagPerCycleAndPerObject) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  // "heavy" takes 15 ms of (simulated) time in cycle 0: the cycle ends 5 ms after its deadline.
  m.addThread("heavy", 10, [&] {
    if (p.cycle().index == 0) clock.advanceNs(msToNs(15));
  });
  m.addThread("light", 10, [] {});
  p.runCycles(1);
  const Scheduler& s = p.scheduler();
  EXPECT_EQ(s.cycleStats().overruns, 1u);
  EXPECT_EQ(s.cycleStats().last_overrun_ns, msToNs(5));
  EXPECT_EQ(s.cycleStats().last_duration_ns, msToNs(15));
  // "light" ran after "heavy" in cycle 0: it started 15 ms after it was due.
  EXPECT_EQ(s.stats(1).last_lag_ns, msToNs(15));
  EXPECT_EQ(s.stats(1).max_lag_ns, msToNs(15));
  EXPECT_EQ(s.stats(0).last_duration_ns, msToNs(15));
  // The next cycle starts at once, late, in quantum 1 (nominal 10 ms, actual 15 ms): 5 ms of lag.
  p.runCycles(1);
  EXPECT_EQ(p.cycle().index, 1);
  EXPECT_EQ(s.cycleStats().last_start_lag_ns, msToNs(5));
  EXPECT_EQ(s.stats(0).last_lag_ns, msToNs(5));
  EXPECT_EQ(s.stats(1).last_lag_ns, msToNs(5));
  EXPECT_EQ(s.cycleStats().skipped_quanta, 0u);
  EXPECT_EQ(s.cycleStats().overruns, 1u);  // cycle 1 ended at 15 ms, before its 20 ms deadline
  EXPECT_EQ(s.cycleStats().last_overrun_ns, msToNs(-5));
  // Cycle 2 is on time again.
  p.runCycles(1);
  EXPECT_EQ(p.cycle().index, 2);
  EXPECT_EQ(s.cycleStats().last_start_lag_ns, 0);
  EXPECT_EQ(s.stats(0).last_lag_ns, 0);
  // The overrun is in the trace, and in the dump.
  const std::string trace = p.drainTrace();
  EXPECT_NE(trace.find("{\"cycle\":0,\"t\":0,\"event\":\"overrun\",\"lag_ms\":5}"), std::string::npos) << trace;
  EXPECT_NE(p.dump().find("overruns 1"), std::string::npos);
}

TEST(Scheduler, SkipsWholeQuantaAndCountsMissedRuns) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  std::vector<std::int64_t> cycles;
  m.addThread("t", 10, [&] {
    cycles.push_back(p.cycle().index);
    if (p.cycle().index == 1) clock.advanceNs(msToNs(32));  // cycle 1 ends at 42 ms
  });
  m.addThread("slow", 20, [] {});
  p.runCycles(3);
  // Cycle 1 started at 10 ms and ended at 42 ms: quanta 2 and 3 passed; the next cycle is quantum 4.
  EXPECT_EQ(cycles, (std::vector<std::int64_t>{0, 1, 4}));
  const Scheduler& s = p.scheduler();
  EXPECT_EQ(s.cycleStats().skipped_quanta, 2u);
  EXPECT_EQ(s.cycleStats().max_overrun_ns, msToNs(22));    // cycle 1: ended at 42 ms, deadline 20 ms
  EXPECT_EQ(s.cycleStats().last_overrun_ns, msToNs(-8));   // cycle 4: ended at 42 ms, deadline 50 ms
  EXPECT_EQ(s.cycleStats().last_start_lag_ns, msToNs(2));  // quantum 4 starts at 40 ms nominal
  EXPECT_EQ(s.stats(0).missed, 2u);                        // due at quanta 2, 3 and 4, ran once (at 4)
  EXPECT_EQ(s.stats(0).last_lag_ns, msToNs(42 - 20));      // due at quantum 2 (20 ms), started at 42 ms
  EXPECT_EQ(s.stats(1).missed, 1u);                        // period 2 quanta: due at 2 and 4, ran once; next due at 6
  EXPECT_EQ(s.stats(1).runs, 2u);
}

TEST(Scheduler, AThrowingObjectIsCountedAsAFaultAndTheOthersStillRun) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  int after = 0;
  m.addThread("bad", 10, [] { throw std::runtime_error("boom"); });
  m.addThread("good", 10, [&] { ++after; });
  p.runCycles(3);
  EXPECT_EQ(after, 3);
  EXPECT_EQ(p.faults(), 3u);
  EXPECT_EQ(p.scheduler().stats(0).faults, 3u);
  EXPECT_NE(p.drainTrace().find("\"event\":\"fault\",\"object\":\"M.bad\""), std::string::npos);
}

TEST(Scheduler, RunUntilStopsWhenThePredicateHolds) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  int n = 0;
  m.addThread("t", 30, [&] { ++n; });
  EXPECT_TRUE(p.runUntil([&] { return n == 4; }, 1000));
  EXPECT_EQ(p.cycle().index, 9);          // runs at cycles 0, 3, 6, 9
  EXPECT_EQ(clock.nowNs(), msToNs(100));  // and time was stepped to the next quantum
  EXPECT_FALSE(p.runUntil([] { return false; }, 5));
  EXPECT_EQ(p.cycle().index, 14);
}

TEST(Scheduler, WallClockSleepsToKeepThePeriod) {
  WallClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  int n = 0;
  m.addThread("t", 10, [&] { ++n; });
  const std::int64_t t0 = clock.nowNs();
  p.runCycles(5);
  const std::int64_t elapsed = clock.nowNs() - t0;
  EXPECT_EQ(n, 5);
  EXPECT_GE(elapsed, msToNs(50) - msToNs(1));  // five quanta (the last sleep ends at 50 ms)
}

}  // namespace
}  // namespace domo::slate
