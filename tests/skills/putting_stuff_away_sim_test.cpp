// PuttingStuffAway (thesis §10.4, Fig. 10-16) end to end on the simulated Domo with the shared rig
// (examples/support/putting_stuff_away_rig.hpp): the shelf tested, the bottle the person hands over put on
// it; the bottle taken away mid-task and handed over again; the shelf moved and tested again before the
// placement. Scored with the simulator's truth. PUTAWAY_DEBUG=1 prints the stages as they change.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "domo/core/data_path.hpp"
#include "allocation_counter.hpp"
#include "support/putting_stuff_away_rig.hpp"

using namespace domo;
using namespace domo::skills;
using slate::Stage;

namespace {

sim::Scenario scene() { return sim::loadScenario(dataPath("skills/scenarios/putting_stuff_away.json")); }

struct Rig : examples::PuttingStuffAwayRig {
  Rig() : examples::PuttingStuffAwayRig(scene(), examples::puttingStuffAwaySimParams()) {
    if (std::getenv("PUTAWAY_DEBUG")) {
      after_cycle = [this] {
        const Stage st = skill->stage(), t = s.surface_test->stage(), g = c.assisted_grasp->stage(),
                    p = s.surface_place->stage();
        if (st != last_[0] || t != last_[1] || g != last_[2] || p != last_[3]) {
          std::printf("%7.2f PuttingStuffAway %-12s SurfaceTest %-12s AssistedGrasp %-12s SurfacePlace %-12s head %s\n",
                      process->now(), std::string(slate::toString(st)).c_str(), std::string(slate::toString(t)).c_str(),
                      std::string(slate::toString(g)).c_str(), std::string(slate::toString(p)).c_str(),
                      owner(robot::Resource::head).c_str());
          last_[0] = st;
          last_[1] = t;
          last_[2] = g;
          last_[3] = p;
        }
      };
    }
  }
  Stage last_[4] = {Stage::failure, Stage::failure, Stage::failure, Stage::failure};
};

void expectPutAway(const Rig& rig) {
  EXPECT_EQ(rig.skill->outcome(), PuttingStuffAwayOutcome::placed) << toString(rig.skill->outcome());
  EXPECT_TRUE(rig.onTheBoard());
  EXPECT_LT(rig.tiltDeg(), 20.0);  // upright (upside down would be 180°)
  EXPECT_FALSE(rig.inHand());
  EXPECT_EQ(rig.robot.instabilityCount(), 0u);
}

}  // namespace

TEST(PuttingStuffAwaySim, TheBottleThePersonHandsOverIsPutOnTheShelf) {
  Rig rig;
  rig.request->set(true);
  std::size_t allocations = 0;
  int cycles = 0;
  bool done = false;
  for (int i = 0; i < 100 * 120 && !done; ++i) {
    {
      domo::test::AllocationCounter count;
      rig.tick();
      if (++cycles > 10) allocations += count.allocations();  // after the first cycles of every module
    }
    rig.perceive();
    done = rig.finished();
  }
  ASSERT_TRUE(done) << "stage " << slate::toString(rig.skill->stage());
  ASSERT_EQ(rig.skill->successes(), 1u) << toString(rig.skill->outcome());
  EXPECT_EQ(rig.skill->tests(), 1);
  EXPECT_EQ(rig.skill->takes(), 1);
  EXPECT_EQ(rig.skill->places(), 1);
  EXPECT_EQ(rig.skill->shelfMoves(), 0);
  EXPECT_EQ(rig.skill->itemsLost(), 0);
  EXPECT_EQ(rig.skill->surface().outcome, SurfaceOutcome::found);
  EXPECT_LT(rig.skill->edgeShift(), rig.skill->params().moved_distance);  // seen again where it was tested
  EXPECT_EQ(rig.s.surface_place->decision().placement, Placement::upright);
  rig.request->set(false);
  rig.run(2.0);
  expectPutAway(rig);
  EXPECT_EQ(rig.owner(robot::Resource::right_arm), "RetractArm.right");
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(rig.process->faults(), 0u);
  RecordProperty("sim_seconds", static_cast<int>(rig.process->now()));
}

TEST(PuttingStuffAwayParams, RejectBadValues) {
  PuttingStuffAwayParams p;
  EXPECT_NO_THROW(p.validate());
  p.moved_distance = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.look_timeout = p.look_time;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.max_takes = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.skill_boost = std::nan("");
  EXPECT_THROW(p.validate(), std::invalid_argument);
}
