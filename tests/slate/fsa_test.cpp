// FSAs, thesis §5.2.1: states return the next state; a per-state timeout advances to a defined next
// state; the FSA resets to idle when its module loses a resource it needs.
#include "domo/slate/fsa.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "domo/slate/module.hpp"
#include "test_modules.hpp"

namespace domo::slate {
namespace {

using test::Open;

TEST(Fsa, StatesReturnTheNextState) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  Fsa& f = m.addFsa("f", 10);
  std::vector<std::string> log;
  int n = 0;
  Fsa::StateId b = 0, c = 0;
  const Fsa::StateId a = f.addState("A", [&] {
    log.push_back(std::string("A") + (f.justEntered() ? "*" : ""));
    return ++n == 3 ? b : Fsa::kStay;
  });
  b = f.addState("B", [&] {
    log.push_back(std::string("B") + (f.justEntered() ? "*" : ""));
    return c;
  });
  c = f.addState("C", [&] {
    log.push_back(std::string("C") + (f.justEntered() ? "*" : ""));
    return Fsa::kStay;
  });
  EXPECT_EQ(f.idle(), a);
  p.runCycles(6);
  const std::vector<std::string> expected = {"A*", "A", "A", "B*", "C*", "C"};
  EXPECT_EQ(log, expected);
  EXPECT_EQ(f.current(), c);
  EXPECT_EQ(f.currentName(), "C");
  EXPECT_EQ(f.transitions(), 2u);
  // B returned C in cycle 3, so C was entered at that cycle's nominal time (30 ms); the last cycle
  // was cycle 5 (50 ms).
  EXPECT_EQ(f.timeInStateNs(), msToNs(20));
}

TEST(Fsa, TimeoutAdvancesToTheDefinedNextState) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  Fsa& f = m.addFsa("f", 10);
  std::vector<std::int64_t> a_cycles, b_cycles;
  const Fsa::StateId a = f.addState("A", [&] {
    a_cycles.push_back(p.cycle().index);
    return Fsa::kStay;
  });
  const Fsa::StateId b = f.addState("B", [&] {
    b_cycles.push_back(p.cycle().index);
    return Fsa::kStay;
  });
  f.setTimeout(a, 50, b);
  p.runCycles(8);
  // A entered at t = 0; at cycle 5 (t = 50 ms) it has been in A for 50 ms: B runs from cycle 5.
  EXPECT_EQ(a_cycles, (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(b_cycles, (std::vector<std::int64_t>{5, 6, 7}));
  const std::string trace = p.drainTrace();
  EXPECT_NE(trace.find("{\"cycle\":5,\"t\":0.05,\"event\":\"fsa\",\"module\":\"M\",\"fsa\":\"f\","
                       "\"from\":\"A\",\"to\":\"B\",\"reason\":\"timeout\",\"time_in_state\":0.05}"),
            std::string::npos)
      << trace;
}

TEST(Fsa, TimeoutFiresAtTheFirstUpdateAfterItExpires) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  Fsa& f = m.addFsa("f", 20);  // updates at 0, 20, 40, 60 ms
  std::int64_t entered_b = -1;
  const Fsa::StateId a = f.addState("A", [] { return Fsa::kStay; });
  const Fsa::StateId b = f.addState("B", [&] {
    if (f.justEntered()) entered_b = p.cycle().index;
    return Fsa::kStay;
  });
  f.setTimeout(a, 50, b);
  p.runCycles(10);
  EXPECT_EQ(entered_b, 6);  // 60 ms: the first update at or after 50 ms in A
}

TEST(Fsa, TimeoutRestartsOnEveryEntry) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  Fsa& f = m.addFsa("f", 10);
  std::vector<std::int64_t> entries;
  Fsa::StateId b = 0;
  const Fsa::StateId a = f.addState("A", [&] {
    if (f.justEntered()) entries.push_back(p.cycle().index);
    return Fsa::kStay;
  });
  b = f.addState("B", [&] { return a; });  // back to A immediately
  f.setTimeout(a, 30, b);
  p.runCycles(12);
  // A entered at 0; timeout at 3 -> B (runs, returns A) -> A entered at the end of cycle 3, first
  // update cycle 4 (entry time 30 ms); timeout at 60 ms (cycle 6) -> ... entries at 0, 4, 7, 10.
  EXPECT_EQ(entries, (std::vector<std::int64_t>{0, 4, 7, 10}));
}

TEST(Fsa, ResetsToIdleWhenItLosesANeededResource) {
  SteppedClock clock;
  Process p(clock);
  Arbitrator& arm = p.arbitrator("Arm");
  auto& owner = p.add<Open>("Owner");
  auto& rival = p.add<Open>("Rival");
  owner.competes(arm, 1.0);
  rival.competes(arm, 2.0);
  Fsa& f = owner.addFsa("f", 10);
  Fsa::StateId working = 0;
  const Fsa::StateId idle = f.addState("Idle", [&] {
    owner.request(arm);
    return owner.owns(arm) ? working : Fsa::kStay;
  });
  working = f.addState("Working", [] { return Fsa::kStay; });
  f.needs(arm);
  bool rival_wants = false;
  rival.addThread("t", 10, [&] {
    if (rival_wants) rival.request(arm);
  });
  p.runCycles(3);  // cycle 0: request; granted at its end; cycle 1: Working
  EXPECT_EQ(f.current(), working);
  rival_wants = true;
  p.runCycles(1);  // cycle 3: Rival requests and wins at the end of the cycle
  EXPECT_EQ(arm.owner(), rival.id());
  EXPECT_EQ(f.current(), working);  // the FSA notices at its next update
  p.runCycles(1);                   // cycle 4: reset to Idle, Idle runs (requests again, not owner)
  EXPECT_EQ(f.current(), idle);
  const std::string trace = p.drainTrace();
  EXPECT_NE(trace.find("\"from\":\"Working\",\"to\":\"Idle\",\"reason\":\"resource_lost\""), std::string::npos)
      << trace;
}

TEST(Fsa, VoluntaryReleaseDoesNotReset) {
  SteppedClock clock;
  Process p(clock);
  Arbitrator& arm = p.arbitrator("Arm");
  auto& m = p.add<Open>("M");
  m.competes(arm, 1.0);
  Fsa& f = m.addFsa("f", 10);
  Fsa::StateId done = 0;
  Fsa::StateId working = 0;
  f.addState("Idle", [&] {
    m.request(arm);
    return m.owns(arm) ? working : Fsa::kStay;
  });
  working = f.addState("Working", [&] {
    m.release(arm);
    return done;
  });
  done = f.addState("Done", [] { return Fsa::kStay; });
  f.needs(arm);
  p.runCycles(6);
  EXPECT_EQ(f.current(), done);
  EXPECT_EQ(arm.owner(), kNoModule);
}

TEST(Fsa, AnUnknownNextStateIsCountedAndIgnored) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  Fsa& f = m.addFsa("f", 10);
  const auto a = f.addState("A", [] { return Fsa::StateId{42}; });
  p.runCycles(3);
  EXPECT_EQ(f.current(), a);
  EXPECT_EQ(f.badTransitions(), 3u);
  EXPECT_EQ(f.transitions(), 0u);
}

TEST(Fsa, ExplicitResetAndCustomIdle) {
  SteppedClock clock;
  Process p(clock);
  auto& m = p.add<Open>("M");
  Fsa& f = m.addFsa("f", 10);
  Fsa::StateId idle = 0;
  const Fsa::StateId run = f.addState("Run", [] { return Fsa::kStay; });
  idle = f.addState("Idle", [&] { return run; });
  f.setIdle(idle);
  EXPECT_EQ(f.current(), idle);
  p.runCycles(3);
  EXPECT_EQ(f.current(), run);
  f.reset();
  p.runCycles(1);  // reset to Idle, which returns Run
  EXPECT_EQ(f.current(), run);
  const std::string trace = p.drainTrace();
  EXPECT_NE(trace.find("\"from\":\"Run\",\"to\":\"Idle\",\"reason\":\"reset\""), std::string::npos) << trace;
}

}  // namespace
}  // namespace domo::slate
