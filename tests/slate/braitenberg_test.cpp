// The §5.2.2 example program (SeekLight / AvoidLight with a 1000 ms hysteresis) on a scripted
// vehicle: the switching behaviour, cycle by cycle.
#include "domo/slate/braitenberg.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace domo::slate::braitenberg {
namespace {

// Light readings scripted over process time; records what the vehicle is told to drive.
class ScriptedVehicle final : public Vehicle {
 public:
  explicit ScriptedVehicle(const Process& p) : p_(p) {}
  Light light() const noexcept override {
    const double t = p_.now();
    const bool bright = (t >= 2.0 - 1e-9 && t < 2.2 - 1e-9) || (t >= 4.0 - 1e-9 && t < 6.0 - 1e-9);
    return bright ? Light{80.0, 60.0} : Light{30.0, 20.0};  // sum 140 > 100, or 50
  }
  void drive(const Motors& m) noexcept override { drives.push_back({p_.cycle().index, m}); }

  struct Drive {
    std::int64_t cycle;
    Motors motors;
  };
  std::vector<Drive> drives;

 private:
  const Process& p_;
};

TEST(Braitenberg, SeekLightByDefaultAvoidLightForAtLeastOneSecond) {
  SteppedClock clock;
  Process p(clock);
  ScriptedVehicle vehicle(p);
  Program prog = Program::declare(p, vehicle);
  std::vector<ModuleId> owner;  // owner after each cycle
  for (int k = 0; k < 800; ++k) {
    p.runCycles(1);
    owner.push_back(prog.arbitrator.owner());
  }
  const ModuleId seek = prog.seek.id(), avoid = prog.avoid.id();
  for (int k = 0; k < 800; ++k) {
    // Flash at 2.0-2.2 s: the inhibit thread (every 500 ms) raises AvoidLight at 2.0 s; the
    // hysteresis holds it until 3.0 s although the light is normal again from 2.2 s.
    // Sustained light 4.0-6.0 s: raised at 4.0, 4.5, 5.0 and 5.5 s, each renewing the 1000 ms hold;
    // SeekLight regains the wire 1000 ms after the last raise, at 6.5 s.
    const bool avoiding = (k >= 200 && k < 300) || (k >= 400 && k < 650);
    ASSERT_EQ(owner[static_cast<std::size_t>(k)], avoiding ? avoid : seek) << "cycle " << k;
  }
  EXPECT_EQ(prog.arbitrator.ownerChanges(), 5u);  // acquired, 2.0, 3.0, 4.0, 6.5
  EXPECT_EQ(p.scheduler().cycleStats().overruns, 0u);

  // The vehicle is driven every 100 ms with what the owner wrote in an earlier cycle: crossed
  // (2b, towards the light) under SeekLight, uncrossed (2a, away) under AvoidLight.
  ASSERT_EQ(vehicle.drives.size(), 80u);
  auto driveAt = [&](std::int64_t cycle) {
    for (const auto& d : vehicle.drives) {
      if (d.cycle == cycle) return d.motors;
    }
    ADD_FAILURE() << "no drive at cycle " << cycle;
    return Motors{};
  };
  EXPECT_EQ(driveAt(0), (Motors{0.0, 0.0}));      // the wire's initial value
  EXPECT_EQ(driveAt(100), (Motors{20.0, 30.0}));  // SeekLight, crossed
  EXPECT_EQ(driveAt(200), (Motors{20.0, 30.0}));  // the value published before the switch
  EXPECT_EQ(driveAt(210), (Motors{80.0, 60.0}));  // AvoidLight, uncrossed, bright
  EXPECT_EQ(driveAt(290), (Motors{30.0, 20.0}));  // AvoidLight still, normal light
  EXPECT_EQ(driveAt(310), (Motors{20.0, 30.0}));  // SeekLight again
  EXPECT_EQ(driveAt(600), (Motors{80.0, 60.0}));  // AvoidLight throughout the sustained light
  EXPECT_EQ(driveAt(640), (Motors{30.0, 20.0}));
  EXPECT_EQ(driveAt(660), (Motors{20.0, 30.0}));

  const std::string trace = p.drainTrace();
  EXPECT_NE(trace.find("{\"cycle\":200,\"t\":2,\"event\":\"ownership\",\"arbitrator\":\"MotorArb\",\"from\":"
                       "\"SeekLight\",\"to\":\"AvoidLight\",\"reason\":\"priority\",\"priority\":4}"),
            std::string::npos)
      << trace;
  EXPECT_NE(trace.find("{\"cycle\":300,\"t\":3,\"event\":\"ownership\",\"arbitrator\":\"MotorArb\",\"from\":"
                       "\"AvoidLight\",\"to\":\"SeekLight\",\"reason\":\"priority\",\"priority\":2}"),
            std::string::npos)
      << trace;
}

TEST(Braitenberg, WithoutHysteresisAvoidLightHoldsOnlyTheCyclesItIsRaised) {
  SteppedClock clock;
  Process p(clock);
  ScriptedVehicle vehicle(p);
  Params params;
  params.hysteresis_ms = 0;
  Program prog = Program::declare(p, vehicle, params);
  std::vector<std::int64_t> avoid_cycles;
  for (int k = 0; k < 700; ++k) {
    p.runCycles(1);
    if (prog.arbitrator.owner() == prog.avoid.id()) avoid_cycles.push_back(k);
  }
  // Rapid switching: one cycle per raise of the inhibit thread.
  EXPECT_EQ(avoid_cycles, (std::vector<std::int64_t>{200, 400, 450, 500, 550}));
}

}  // namespace
}  // namespace domo::slate::braitenberg
