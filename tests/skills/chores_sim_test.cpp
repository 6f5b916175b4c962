// HelpWithChores (thesis §10.5, Fig. 10-21) on the simulated Domo (ChoresRig: help_with_chores.json, every
// task skill on one process, PersonDetect and ShelfDetect on the rendered right-eye frames, the realistic
// calibration error). The person speaks: espeak-ng into the robot's microphone, pocketsphinx in
// VocalRequest. Outcomes are asserted through the skills' own counters and stages and the resources'
// owners; the simulator's truth (where the bottle and the box are) only scores.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "allocation_counter.hpp"
#include "support/chores_rig.hpp"

using namespace domo;
using namespace domo::skills;
using examples::ChoresRig;
using robot::Resource;
using speech::Command;

namespace {

sim::PersonAction action(sim::PersonAction::Type type, const std::string& object = "", double timeout = 20.0) {
  sim::PersonAction a;
  a.type = type;
  a.object = object;
  a.timeout = timeout;
  return a;
}

void debugTrace(ChoresRig& r) {
  if (!std::getenv("CHORES_DEBUG")) return;
  r.after_cycle = [&r] {
    if (std::lround(r.process->now() * 100) % 50 != 0) return;
    const ChoresSkills& s = r.skills();
    std::printf("t %.1f person %s | heard '%s' (%s) | grasp %s give %s fixture %s | arm %s/%s hand %s head %s\n",
                r.process->now(), r.robot.person().currentAction().c_str(),
                std::string(s.vocal->last().phrase_text.view()).c_str(),
                std::string(speech::name(s.vocal->last().command)).c_str(),
                std::string(slate::toString(s.chapter8.assisted_grasp->stage())).c_str(),
                std::string(slate::toString(s.chapter8.assisted_give->stage())).c_str(),
                std::string(slate::toString(s.bimanual.fixture->stage())).c_str(), r.owner(Resource::right_arm).c_str(),
                r.owner(Resource::left_arm).c_str(), r.owner(Resource::right_hand).c_str(),
                r.owner(Resource::head).c_str());
  };
}

/// The arms back with RetractArm, the task arbitrators free.
void expectRetracted(const ChoresRig& r) {
  EXPECT_EQ(r.owner(Resource::right_arm), "RetractArm.right");
  EXPECT_EQ(r.owner(Resource::left_arm), "RetractArm.left");
  EXPECT_EQ(r.skills().right.task.owner(), slate::kNoModule);
  EXPECT_EQ(r.skills().left.task.owner(), slate::kNoModule);
}

}  // namespace

TEST(ChoresSim, TakeThenGiveItBackBySpeech) {
  ChoresRig r;
  debugTrace(r);
  const ChoresSkills& s = r.skills();
  EXPECT_EQ(s.bound_by_default, 5u);  // take, hold, help → AssistedGrasp; give → AssistedGive; shelf → SurfacePlace
  r.run(1.0);
  EXPECT_EQ(r.owner(Resource::head), "PersonSeek");  // the head's default
  r.say("domo take");
  r.enqueue(action(sim::PersonAction::Type::hand_over, "bottle"));
  r.enqueue(action(sim::PersonAction::Type::wait_held, "bottle"));
  const AssistedGrasp& grasp = *s.chapter8.assisted_grasp;
  ASSERT_TRUE(r.runUntil(30.0, [&] { return grasp.successes() > 0 || grasp.failures() > 0; }))
      << "AssistedGrasp in " << slate::toString(grasp.stage());
  EXPECT_EQ(s.vocal->last().command, Command::take);
  EXPECT_FALSE(s.vocal->last().from_text);  // heard through the microphone
  EXPECT_EQ(grasp.successes(), 1u);
  EXPECT_TRUE(r.inRobotHand("bottle"));
  EXPECT_FALSE(s.vocal->requested(Command::take));  // ended when the skill finished (ChoresRequests)
  // "allow RetractArm to lower the arm", the gaze back with the person.
  ASSERT_TRUE(r.runUntil(5.0, [&] { return r.owner(Resource::right_arm) == "RetractArm.right"; }));
  EXPECT_EQ(r.owner(Resource::head), "PersonSeek");
  r.run(1.0);
  EXPECT_TRUE(r.inRobotHand("bottle"));  // PowerGrasp keeps holding it

  r.say("domo give it back");
  r.enqueue(action(sim::PersonAction::Type::take_back, "bottle", 25.0));
  const AssistedGive& give = *s.chapter8.assisted_give;
  ASSERT_TRUE(r.runUntil(35.0, [&] { return give.successes() > 0 || give.failures() > 0; }))
      << "AssistedGive in " << slate::toString(give.stage());
  EXPECT_EQ(s.vocal->last().command, Command::give);
  EXPECT_EQ(give.successes(), 1u);
  EXPECT_EQ(grasp.successes(), 1u);  // not started again
  r.run(2.0);
  EXPECT_TRUE(r.withThePerson("bottle"));
  EXPECT_FALSE(r.inRobotHand("bottle"));
  expectRetracted(r);
  EXPECT_EQ(r.owner(Resource::head), "PersonSeek");
  EXPECT_EQ(r.process->faults(), 0u);
}
