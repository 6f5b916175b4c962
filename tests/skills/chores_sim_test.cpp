// HelpWithChores (thesis §10.5, Fig. 10-21) on the simulated Domo (ChoresRig: help_with_chores.json, every
// task skill on one process, PersonDetect and ShelfDetect on the rendered right-eye frames, the realistic
// calibration error). The person speaks: espeak-ng into the robot's microphone, pocketsphinx in
// VocalRequest. Outcomes are asserted through the skills' own counters and stages and the resources'
// owners; the simulator's truth (where the bottle and the box are) only scores.
#include <gtest/gtest.h>

#include <cmath>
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
    std::printf(
        "t %.1f reach %d contact %d grabs %d person %s | heard '%s' (%s) | grasp %s give %s fixture %s | arm %s/%s "
        "hand %s head %s\n",
        r.process->now(), static_cast<int>(s.chapter8.reach->status().value().phase),
        s.right.contact.output().value().contact, static_cast<int>(s.requests->interrupted()),
        r.robot.person().currentAction().c_str(), std::string(s.vocal->last().phrase_text.view()).c_str(),
        std::string(speech::name(s.vocal->last().command)).c_str(),
        std::string(slate::toString(s.chapter8.assisted_grasp->stage())).c_str(),
        std::string(slate::toString(s.chapter8.assisted_give->stage())).c_str(),
        std::string(slate::toString(s.bimanual.fixture->stage())).c_str(), r.owner(Resource::right_arm).c_str(),
        r.owner(Resource::left_arm).c_str(), r.owner(Resource::right_hand).c_str(), r.owner(Resource::head).c_str());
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
  EXPECT_EQ(s.requests->completed(), 2u);    // "take" and "give" ended by their skills
  EXPECT_EQ(s.requests->interrupted(), 0u);  // the person's hand-over and tug are no grab
  expectRetracted(r);
  EXPECT_EQ(r.owner(Resource::head), "PersonSeek");
  EXPECT_EQ(r.process->faults(), 0u);
}

TEST(ChoresSim, StopDuringATaskRelinquishesTheArm) {
  // "domo stop" while AssistedGrasp offers the open hand: the request ends, the skill goes back to Wait and
  // RetractArm takes the arm (Fig. 10-21: "A task can be interrupted prematurely by ... asking it to stop").
  ChoresRig r;
  debugTrace(r);
  const ChoresSkills& s = r.skills();
  const AssistedGrasp& grasp = *s.chapter8.assisted_grasp;
  r.say("domo take");
  ASSERT_TRUE(r.runUntil(15.0, [&] { return grasp.stage() == slate::Stage::detect; }))
      << "AssistedGrasp in " << slate::toString(grasp.stage());
  EXPECT_EQ(r.owner(Resource::right_arm), "PersonReach.right");
  r.say("domo stop");
  ASSERT_TRUE(r.runUntil(6.0, [&] { return s.vocal->last().command == Command::stop; }));
  EXPECT_FALSE(s.vocal->requested(Command::take));
  r.run(0.1);
  EXPECT_EQ(grasp.stage(), slate::Stage::wait);
  EXPECT_EQ(grasp.successes() + grasp.failures(), 0u);  // cancelled, not finished
  expectRetracted(r);
  ASSERT_TRUE(r.runUntil(6.0, [&] { return s.right.retract.status().value().phase == MotorPhase::arrived; }));
  r.run(3.0);  // and it stays there: nothing raises the skill again
  EXPECT_EQ(grasp.stage(), slate::Stage::wait);
  expectRetracted(r);
  EXPECT_EQ(r.owner(Resource::head), "PersonSeek");
}

TEST(ChoresSim, HoldTheBoxThenLowerIt) {
  // "domo hold the box": BimanualFixture cues with both arms; the box fixture puts the box between the
  // palms (the person cannot hand a box over); BimanualServo holds it. "domo lower the box": BimanualPlace
  // lowers it onto the table until it is felt, the palms open and RetractArm takes both arms.
  ChoresRig r;
  debugTrace(r);
  const ChoresSkills& s = r.skills();
  const BimanualFixture& fixture = *s.bimanual.fixture;
  r.say("domo hold the box");
  r.enqueue(action(sim::PersonAction::Type::wait_held, "box", 40.0));
  ASSERT_TRUE(r.runUntil(30.0,
                         [&] {
                           return r.box_fixture.state == examples::BoxFixture::State::released &&
                                  fixture.stage() == slate::Stage::success;
                         }))
      << "BimanualFixture in " << slate::toString(fixture.stage());
  EXPECT_EQ(s.vocal->last().command, Command::box);
  EXPECT_FALSE(s.vocal->last().from_text);
  r.run(2.0);
  EXPECT_EQ(s.bimanual.servo->lastStatus().phase, BimanualPhase::holding);
  EXPECT_EQ(r.owner(Resource::right_arm), "BimanualServo");
  EXPECT_EQ(r.owner(Resource::left_arm), "BimanualServo");
  const double held_z = r.objectW("box").z();
  const double table_top = r.robot.scenario().table.position.z();
  EXPECT_GT(held_z, table_top + 0.08 + 0.01);  // held off the table (measured 1.8 cm above it)
  r.say("domo lower the box");
  ASSERT_TRUE(r.runUntil(25.0, [&] { return fixture.successes() + fixture.failures() > 0; }))
      << "BimanualFixture in " << slate::toString(fixture.stage()) << " place " << toString(fixture.place().phase());
  EXPECT_EQ(s.vocal->last().command, Command::lower);
  EXPECT_EQ(fixture.successes(), 1u);
  EXPECT_EQ(fixture.outcome(), BimanualOutcome::placed);
  const Vec3 left_at = r.objectW("box");
  r.run(3.0);
  // On the table (its 0.16 m height resting on the top), upright, and it stays on it while both arms retract.
  EXPECT_NEAR(r.objectW("box").z(), table_top + 0.08, 0.01);
  EXPECT_GT(r.robot.objectPose("box").linear().col(2).z(), std::cos(10.0 * M_PI / 180.0));
  // Measured 3.6 cm: the retracting right hand, still touching the box, slides it on the table (in
  // bimanual_box.json's set-up it stays within 2 cm, BimanualSim.PlacesTheBoxOnTheTableAndLetsGo).
  EXPECT_LT((r.objectW("box") - left_at).norm(), 0.05);
  expectRetracted(r);
  EXPECT_FALSE(s.vocal->requested(Command::lower));  // ended when the skill finished
  EXPECT_EQ(s.requests->interrupted(), 0u);          // the box put between the palms is no grab
  EXPECT_EQ(r.owner(Resource::head), "PersonSeek");
}

TEST(ChoresSim, StopWhileHoldingTheBoxLetsItGo) {
  // "domo stop" while BimanualFixture holds the box: both arms are relinquished to RetractArm, BimanualServo
  // stops squeezing and the box is left on the table below.
  ChoresRig r;
  debugTrace(r);
  const ChoresSkills& s = r.skills();
  const BimanualFixture& fixture = *s.bimanual.fixture;
  r.say("domo hold the box");
  ASSERT_TRUE(r.runUntil(30.0,
                         [&] {
                           return r.box_fixture.state == examples::BoxFixture::State::released &&
                                  fixture.stage() == slate::Stage::success;
                         }))
      << "BimanualFixture in " << slate::toString(fixture.stage());
  r.run(1.0);
  ASSERT_EQ(r.owner(Resource::right_arm), "BimanualServo");
  r.say("domo stop");
  ASSERT_TRUE(r.runUntil(6.0, [&] { return s.vocal->last().command == Command::stop; }));
  r.run(0.1);
  EXPECT_EQ(fixture.stage(), slate::Stage::wait);
  EXPECT_EQ(fixture.successes() + fixture.failures(), 0u);  // cancelled
  expectRetracted(r);
  r.run(3.0);
  EXPECT_EQ(s.bimanual.servo->lastStatus().phase, BimanualPhase::idle);  // nothing squeezes it
  // Resting upright on the table (its centre 0.08 m above the top; held it was 1.8 cm higher), though a
  // retracted hand may still touch it.
  EXPECT_NEAR(r.objectW("box").z() - r.robot.scenario().table.position.z(), 0.08, 0.005);
  EXPECT_GT(r.robot.objectPose("box").linear().col(2).z(), std::cos(10.0 * M_PI / 180.0));
  EXPECT_EQ(fixture.stage(), slate::Stage::wait);
  expectRetracted(r);
}

TEST(ChoresSim, PutThisOnTheShelfRaisesPuttingStuffAwayAndStopEndsIt) {
  // "domo put this on the shelf" raises PuttingStuffAway on the HelpWithChores process (bound by name): it
  // leaves Wait and looks for the shelf (ShelfSeek on the head); "domo stop" ends it and the arm and the head
  // go back to their defaults. (The placement itself: domo_test_putting_stuff_away_sim, in its own room.)
  ChoresRig r;
  debugTrace(r);
  const ChoresSkills& s = r.skills();
  ASSERT_NE(s.putting_stuff_away, nullptr);
  const PuttingStuffAway& put = *s.putting_stuff_away;
  r.say("domo put this on the shelf");
  ASSERT_TRUE(r.runUntil(8.0, [&] { return s.vocal->last().command == Command::shelf; }));
  bool seeking = false;
  ASSERT_TRUE(r.runUntil(5.0,
                         [&] {
                           seeking = seeking || r.owner(Resource::head) == "ShelfSeek";
                           return put.stage() != slate::Stage::wait && seeking;
                         }))
      << "PuttingStuffAway in " << slate::toString(put.stage()) << ", head " << r.owner(Resource::head);
  r.run(3.0);  // Domo has repeated the phrase (the microphone is muted while it speaks) and is still at it
  EXPECT_NE(put.stage(), slate::Stage::wait);
  EXPECT_EQ(s.chapter8.assisted_grasp->stage(), slate::Stage::wait);  // no hand-over before the shelf is known
  r.say("domo stop");
  ASSERT_TRUE(r.runUntil(6.0, [&] { return s.vocal->last().command == Command::stop; }));
  r.run(0.5);
  EXPECT_FALSE(s.vocal->requested(Command::shelf));
  EXPECT_EQ(put.stage(), slate::Stage::wait);
  EXPECT_EQ(s.surface.surface_test->stage(), slate::Stage::wait);
  r.run(2.0);
  expectRetracted(r);
  EXPECT_EQ(r.owner(Resource::head), "PersonSeek");
}

TEST(ChoresSim, SpeechOutsideTheVocabularyDoesNothing) {
  // A sentence addressed to Domo but outside the vocabulary, and a command without the prefix: both are
  // rejected, nothing is repeated, no skill leaves Wait and the arms stay with RetractArm.
  ChoresRig r;
  debugTrace(r);
  const ChoresSkills& s = r.skills();
  r.say("domo thank you");
  sim::PersonAction pause = action(sim::PersonAction::Type::wait);
  pause.duration = 2.0;
  r.enqueue(pause);
  r.say("take the bottle");
  r.run(9.0);
  EXPECT_GE(s.vocal->heard(), 2u);
  EXPECT_EQ(s.vocal->accepted(), 0u);
  EXPECT_EQ(s.vocal->repeated(), 0u);
  for (const slate::ManualSkill* skill : {static_cast<const slate::ManualSkill*>(s.chapter8.assisted_grasp),
                                          static_cast<const slate::ManualSkill*>(s.chapter8.assisted_give),
                                          static_cast<const slate::ManualSkill*>(s.surface.surface_place),
                                          static_cast<const slate::ManualSkill*>(s.surface.surface_test),
                                          static_cast<const slate::ManualSkill*>(s.bimanual.fixture)}) {
    EXPECT_EQ(skill->stage(), slate::Stage::wait) << skill->name();
  }
  expectRetracted(r);
  EXPECT_EQ(r.owner(Resource::head), "PersonSeek");
}

TEST(ChoresSim, TheObjectTakenAwayEndsTheTask) {
  // "domo give it back", and the person takes the bottle out of the hand while the arm is still on its way:
  // GraspDetect no longer signals a grasp, AssistedGive loses its readiness (it holds nothing to give) and
  // relinquishes the arm to RetractArm; PowerGrasp stops holding (Fig. 10-21: "interrupted prematurely by
  // taking the object away from the robot (GraspDetect)").
  ChoresRig r;
  debugTrace(r);
  const ChoresSkills& s = r.skills();
  r.say("domo take");
  r.enqueue(action(sim::PersonAction::Type::hand_over, "bottle"));
  r.enqueue(action(sim::PersonAction::Type::wait_held, "bottle"));
  const AssistedGrasp& grasp = *s.chapter8.assisted_grasp;
  ASSERT_TRUE(r.runUntil(30.0, [&] { return grasp.successes() > 0 || grasp.failures() > 0; }));
  ASSERT_EQ(grasp.successes(), 1u);
  ASSERT_TRUE(r.runUntil(10.0, [&] { return r.robot.person().idle(); }));
  const AssistedGive& give = *s.chapter8.assisted_give;
  r.say("domo give it back");
  ASSERT_TRUE(r.runUntil(10.0, [&] { return give.stage() == slate::Stage::precondition; }))
      << "AssistedGive in " << slate::toString(give.stage());
  r.enqueue(action(sim::PersonAction::Type::take_away, "bottle"));
  ASSERT_TRUE(r.runUntil(8.0, [&] { return r.withThePerson("bottle"); }));
  ASSERT_TRUE(r.runUntil(3.0, [&] { return !s.right.grasp.output().value().grasped; }));
  r.run(1.0);
  EXPECT_EQ(give.successes() + give.failures(), 0u);
  EXPECT_NE(give.stage(), slate::Stage::precondition);
  EXPECT_FALSE(give.ownsResources());
  EXPECT_EQ(r.owner(Resource::right_arm), "RetractArm.right");
  EXPECT_EQ(r.owner(Resource::right_hand), "GraspRelease.right");
  EXPECT_TRUE(r.withThePerson("bottle"));
}

TEST(ChoresSim, TheWholeProcessTicksDoNotAllocate) {
  // Every module of the HelpWithChores process — VocalRequest listening, PersonDetect, ShelfDetect, the
  // primitives of both arms, the chapter 8, surface and bimanual graphs — through a spoken "domo take"
  // and the hand-over: no allocation in any cycle after the first second. The perception runners and the
  // recogniser's worker run outside the counted tick (the worker on its own thread).
  ChoresRig r;
  const ChoresSkills& s = r.skills();
  r.run(1.0);
  r.say("domo take");
  r.enqueue(action(sim::PersonAction::Type::hand_over, "bottle"));
  const AssistedGrasp& grasp = *s.chapter8.assisted_grasp;
  std::size_t allocations = 0, outside = 0;
  bool done = false;
  for (int k = 0; k < 3000 && !done; ++k) {
    {
      domo::test::AllocationCounter count;
      r.process->runCycles(1);
      allocations += count.allocations();
    }
    {
      domo::test::AllocationCounter count;
      r.outsideTick();
      outside += count.allocations();
    }
    done = grasp.successes() + grasp.failures() > 0;
  }
  ASSERT_TRUE(done) << "AssistedGrasp in " << slate::toString(grasp.stage());
  EXPECT_EQ(grasp.successes(), 1u);
  EXPECT_EQ(s.vocal->accepted(), 1u);
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(outside, 0u);  // the counter sees the perception's image work (OpenCV allocates)
  EXPECT_EQ(r.process->faults(), 0u);
}

TEST(ChoresSim, GrabbingTheArmDuringTheReachEndsTheTask) {
  // The person grabs the robot's wrist while AssistedGrasp's reach is under way: ContactDetect signals the
  // contact, ChoresRequests ends the request and RetractArm takes the arm once the grab ends (Fig. 10-21:
  // "interrupted prematurely by ... grabbing the arm (ContactDetect)").
  ChoresRig r;
  debugTrace(r);
  const ChoresSkills& s = r.skills();
  const AssistedGrasp& grasp = *s.chapter8.assisted_grasp;
  r.say("domo take");
  ASSERT_TRUE(r.runUntil(15.0, [&] { return grasp.stage() == slate::Stage::precondition; }));
  r.run(0.5);
  sim::PersonAction grab = action(sim::PersonAction::Type::grab_arm);
  grab.side = "right";
  grab.duration = 3.0;
  r.enqueue(grab);
  ASSERT_TRUE(r.runUntil(3.0, [&] { return s.requests->interrupted() > 0; }))
      << "AssistedGrasp in " << slate::toString(grasp.stage());
  EXPECT_FALSE(s.vocal->requested(Command::take));
  r.run(0.1);
  EXPECT_EQ(grasp.stage(), slate::Stage::wait);
  EXPECT_EQ(grasp.successes() + grasp.failures(), 0u);
  EXPECT_EQ(r.owner(Resource::right_arm), "RetractArm.right");
  ASSERT_TRUE(r.runUntil(8.0, [&] { return r.robot.person().idle(); }));
  r.run(3.0);  // the grab over, nothing starts the skill again
  EXPECT_EQ(grasp.stage(), slate::Stage::wait);
  EXPECT_EQ(s.requests->interrupted(), 1u);
  expectRetracted(r);
}

TEST(ChoresSim, TheScenarioRunsThrough) {
  // data/sim/scenarios/help_with_chores.json with its scripted person: "domo take" and the hand-over, "domo
  // give it back" and the tug, "domo hold the box" (the box fixture), "domo lower the box", and a closing
  // "domo thank you" that is not a command. Each task ends as asked, one after the other.
  examples::ChoresSetup setup;
  setup.person_script = true;
  ChoresRig r(setup);
  debugTrace(r);
  const ChoresSkills& s = r.skills();
  // Where BimanualPlace left the box: its pose in the cycle BimanualFixture succeeded.
  Iso3 placed = Iso3::Identity();
  bool was_placed = false;
  auto trace = r.after_cycle;
  r.after_cycle = [&, trace] {
    if (trace) trace();
    if (!was_placed && s.bimanual.fixture->successes() > 0) {
      placed = r.robot.objectPose("box");
      was_placed = true;
    }
  };
  ASSERT_TRUE(r.runUntil(100.0, [&] { return r.robot.person().idle(); }))
      << "the person is still at " << r.robot.person().currentAction();
  RecordProperty("simulated_s", static_cast<int>(std::lround(r.process->now())));
  r.run(2.0);
  EXPECT_EQ(r.robot.person().failedCount(), 0);  // every wait for the robot was answered
  EXPECT_EQ(s.vocal->accepted(), 4u);            // take, give, box, lower
  EXPECT_GE(s.vocal->heard(), 5u);               // and "thank you", rejected
  EXPECT_EQ(s.chapter8.assisted_grasp->successes(), 1u);
  EXPECT_EQ(s.chapter8.assisted_give->successes(), 1u);
  EXPECT_EQ(s.bimanual.fixture->successes(), 1u);
  EXPECT_EQ(s.bimanual.fixture->outcome(), BimanualOutcome::placed);
  EXPECT_TRUE(r.withThePerson("bottle"));
  // Placed upright on the table when the palms let go.
  const double table_top = r.robot.scenario().table.position.z();
  ASSERT_TRUE(was_placed);
  EXPECT_NEAR(placed.translation().z(), table_top + 0.08, 0.01);
  EXPECT_GT(placed.linear().col(2).z(), std::cos(10.0 * M_PI / 180.0));
  // Then the retracting arms sweep a hand through it: measured, it is tipped onto a side (its centre
  // 0.11 m above the top) — docs/help-with-chores.md, "What is verified". Still on the table.
  const double above = r.objectW("box").z() - table_top;
  EXPECT_GT(above, 0.07);
  EXPECT_LT(above, 0.12);
  EXPECT_FALSE(r.inRobotHand("box", body::Side::right));
  EXPECT_FALSE(r.inRobotHand("box", body::Side::left));
  expectRetracted(r);
  EXPECT_EQ(r.owner(Resource::head), "PersonSeek");
  EXPECT_EQ(r.process->faults(), 0u);
}
