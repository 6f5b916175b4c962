// Inspection, thesis §5.2.1 "Tools": the live state and the static wiring can be printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "domo/slate/braitenberg.hpp"
#include "test_modules.hpp"

namespace domo::slate {
namespace {

class BrightVehicle final : public braitenberg::Vehicle {
 public:
  braitenberg::Light light() const noexcept override { return {70.0, 40.0}; }
  void drive(const braitenberg::Motors&) noexcept override {}
};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(Inspection, DumpShowsModulesFsasWiresAndArbitration) {
  SteppedClock clock;
  Process p(clock, ProcessParams{"braitenberg"});
  BrightVehicle vehicle;
  auto prog = braitenberg::Program::declare(p, vehicle);
  auto& m = p.add<test::Open>("Watcher");
  Fsa& f = m.addFsa("watch", 10);
  const auto look = f.addState("Look", [] { return Fsa::kStay; });
  const auto idle = f.addState("Idle", [look] { return look; });
  f.setIdle(idle);
  Monostable& mono = p.monostable("Recent", 200);
  m.addThread("poke", 100, [&mono] { mono.trigger(); });  // last triggered in cycle 30
  p.runCycles(37);                                        // t = 0.36 s at the last cycle; Look entered in cycle 0
  const std::string d = p.dump();
  EXPECT_TRUE(contains(d, "process braitenberg: cycle 36, t = 0.360 s, quantum 10 ms, stepped clock")) << d;
  EXPECT_TRUE(contains(d, "module SeekLight\n  thread motor_thread  period 100 ms  runs 4")) << d;
  EXPECT_TRUE(contains(d, "thread inhibit_thread  period 500 ms  runs 1")) << d;
  EXPECT_TRUE(contains(d, "fsa watch  period 10 ms  state Look for 0.360 s  transitions 1")) << d;
  // Too much light (110 > 100): AvoidLight was raised at t = 0 and owns the motors, its own
  // (uncrossed) reading on the wire.
  EXPECT_TRUE(contains(d, "wire Wire:Motors <std::array<double, 2ul>> = [70, 40]  written by AvoidLight in cycle 30"))
      << d;
  EXPECT_TRUE(contains(d, "arbitrator MotorArb  hysteresis 1000 ms  owner AvoidLight since 0.000 s")) << d;
  EXPECT_TRUE(contains(d, "  SeekLight  fixed 2  last 2  now 2  requesting\n")) << d;
  EXPECT_TRUE(contains(d, "  AvoidLight  fixed 1  last 1  now 1  requesting  OWNER\n")) << d;
  EXPECT_TRUE(contains(d, "monostable Recent  200 ms  remaining 130.000 ms  active")) << d;
  EXPECT_EQ(prog.arbitrator.owner(), prog.avoid.id());
}

TEST(Inspection, WiringListsTheDeclarationsAndChecksThem) {
  SteppedClock clock;
  Process p(clock);
  BrightVehicle vehicle;
  braitenberg::Program::declare(p, vehicle);
  p.wire<int>("Orphan");
  p.arbitrator("Unused");
  const std::string w = p.wiring();
  EXPECT_TRUE(contains(w,
                       "module SeekLight\n  thread motor_thread every 100 ms\n  writes Wire:Motors "
                       "<std::array<double, 2ul>> via MotorArb\n  priority 2 on MotorArb\n"))
      << w;
  EXPECT_TRUE(contains(w,
                       "module MotorWriter\n  thread output_thread every 100 ms\n  thread inhibit_thread every "
                       "500 ms\n  reads Wire:Motors"))
      << w;
  EXPECT_TRUE(contains(w, "arbitrator MotorArb (hysteresis 1000 ms) governs Wire:Motors")) << w;
  const auto issues = p.checkWiring();
  auto has = [&](const std::string& s) { return std::find(issues.begin(), issues.end(), s) != issues.end(); };
  EXPECT_TRUE(has("wire 'Orphan' has no writer"));
  EXPECT_TRUE(has("wire 'Orphan' has no reader"));
  EXPECT_TRUE(has("arbitrator 'Unused' has no competing module"));
  EXPECT_EQ(issues.size(), 4u);  // and 'Unused' governs no wire
}

}  // namespace
}  // namespace domo::slate
