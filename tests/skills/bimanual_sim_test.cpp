// BimanualFixture, BimanualCue, BimanualServo and BimanualPlace (thesis §10.2, Fig. 10-5, Fig. 10-6) on
// the simulated Domo (BimanualRig: bimanual_box.json, PersonDetect on the rendered right-eye frames, the
// realistic calibration error). Fixture: the box is put between the palms of the cue posture, pressed
// into the right palm, and held there until BimanualServo holds it (BoxFixture, for the person's hand). Every decision of the skills comes from the
// measured joints and torques and the face PersonDetect finds; the simulator's truth (the box pose, the
// palms) only scores.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "allocation_counter.hpp"
#include "support/bimanual_rig.hpp"

using namespace domo;
using namespace domo::skills;
using examples::BimanualRig;

namespace {

void trace(const BimanualRig& r) {
  const BimanualServoStatus& s = r.servo->lastStatus();
  const Vec3 b = r.boxW();
  if (std::getenv("BIMANUAL_FINE"))
    std::printf("  reached %d %d target z %.3f q_r %.2f %.2f %.2f %.2f %.2f %.2f\n", r.servo->lastStep().right.reached,
                r.servo->lastStep().left.reached, r.servo->lastStep().servo_targets.box.z(),
                r.servo->lastStep().right.command.joints[0].angle, r.servo->lastStep().right.command.joints[1].angle,
                r.servo->lastStep().right.command.joints[2].angle, r.servo->lastStep().right.command.joints[3].angle,
                r.servo->lastStep().right.command.joints[4].angle, r.servo->lastStep().right.command.joints[5].angle);
  std::printf(
      "t %.2f %s att %d servo %s d %.3f held %.3f err %.3f box_W %.3f %.3f %.3f  th %.2f person %d  |f_b| %.1f "
      "|t_b| %.1f  truth box %.3f %.3f %.3f off %.3f  place %s\n",
      r.process->now(), std::string(slate::toString(r.fixture->stage())).c_str(), r.fixture->attempts(),
      toString(s.phase), s.width, s.held_width, s.error, s.box_W.x(), s.box_W.y(), s.box_W.z(), s.heading, s.person,
      s.resultant, s.interaction, b.x(), b.y(), b.z(), r.boxFromPalms().norm(), toString(r.fixture->place().phase()));
}

void debugTrace(BimanualRig& r) {
  if (std::getenv("BIMANUAL_DEBUG")) {
    r.after_cycle = [&r] {
      if (std::lround(r.process->now() * 100) % (std::getenv("BIMANUAL_FINE") ? 5 : 25) == 0) trace(r);
    };
  }
}

// The box "held": its centre moved less than this relative to the palms' midpoint since the grasp
// settled. Measured: 8 cm during the 15 cm pull (the box slides along the palms' faces and stays
// between them); a box pulled out of the palms leaves by 20 cm and more.
constexpr double kSlip = 0.10;

}  // namespace

TEST(BimanualSim, HoldsTheBoxThroughAPersonsPullAndRestoresItsPosition) {
  BimanualRig r;
  debugTrace(r);
  ASSERT_TRUE(r.untilHolding(20.0)) << "stage " << slate::toString(r.fixture->stage());
  EXPECT_EQ(r.fixture->attempts(), 1);
  EXPECT_EQ(r.fixture->contactSide(), body::Side::right);  // the box's weight on the right palm, felt
  r.runUntil(2.0, [] { return false; });
  ASSERT_EQ(r.servo->lastStatus().phase, BimanualPhase::holding);
  const Vec3 rest = r.boxW();
  const Vec3 grasp = r.boxFromPalms();
  const double rest_error = r.servo->lastStatus().error;
  // The person pulls the box toward themselves.
  sim::PersonAction pull;
  pull.type = sim::PersonAction::Type::displace_object;
  pull.object = "box";
  pull.distance = 0.15;  // the person's grip moves 0.15 m (the box lags it; at 0.17 m it is pulled out)
  pull.stiffness = 1000.0;
  pull.duration = 2.0;
  r.robot.person().enqueue(pull);
  double displaced = 0.0, off = 0.0, servo_error = 0.0;
  r.runUntil(6.0, [&] {
    displaced = std::max(displaced, (r.boxW() - rest).norm());
    off = std::max(off, (r.boxFromPalms() - grasp).norm());
    servo_error = std::max(servo_error, r.servo->lastStatus().error);
    return false;
  });
  std::printf("displaced %.3f m, slipped in the palms at most %.3f m, the servo's error at most %.3f m\n", displaced,
              off, servo_error);
  EXPECT_GE(displaced, 0.12);  // measured 0.127 m
  EXPECT_LT(off, kSlip);
  // The position restored and the box still held, by the same grasp.
  r.runUntil(4.0, [] { return false; });
  trace(r);
  EXPECT_EQ(r.fixture->stage(), slate::Stage::success);
  EXPECT_EQ(r.fixture->attempts(), 1);
  EXPECT_EQ(r.servo->lastStatus().phase, BimanualPhase::holding);
  const Vec3 slip = r.boxFromPalms() - grasp;
  std::printf("the box slipped (%.3f %.3f %.3f) m in the palms; %.3f m from its rest\n", slip.x(), slip.y(), slip.z(),
              (r.boxW() - rest).norm());
  EXPECT_LT(slip.norm(), kSlip);
  EXPECT_LT((r.boxW() - rest).norm(), 0.07);                  // measured 5.5 cm: the slip in the palms
  EXPECT_LT(r.servo->lastStatus().error, rest_error + 0.01);  // the servo's own (measured) position restored
}

TEST(BimanualSim, PlacesTheBoxOnTheTableAndLetsGo) {
  BimanualRig r;
  debugTrace(r);
  ASSERT_TRUE(r.untilHolding(20.0)) << "stage " << slate::toString(r.fixture->stage());
  r.runUntil(1.0, [] { return false; });
  r.requestLower(true);
  const bool finished = r.runUntil(15.0, [&] { return r.fixture->outcome() != BimanualOutcome::none; });
  trace(r);
  ASSERT_TRUE(finished) << "stage " << slate::toString(r.fixture->stage());
  EXPECT_EQ(r.fixture->outcome(), BimanualOutcome::placed) << toString(r.fixture->outcome());
  r.hold->set(false);
  r.requestLower(false);
  const Vec3 left_at = r.boxW();
  r.runUntil(3.0, [] { return false; });
  trace(r);
  // On the table (its top at z = 0.07 m; the box 0.16 m tall), upright, and it stays there while both
  // arms retract (RetractArm, the arms' default module, once the skill let go).
  const sim::ObjectSpec& spec = *r.robot.scenario().findObject("box");
  const Iso3 T = r.robot.objectPose("box");
  EXPECT_NEAR(T.translation().z(), r.robot.scenario().table.position.z() + 0.5 * spec.size.z(), 0.01);
  EXPECT_GT(T.linear().col(2).z(), std::cos(10.0 * M_PI / 180.0));
  EXPECT_LT((r.boxW() - left_at).norm(), 0.02);
  EXPECT_EQ(r.owner(robot::Resource::right_arm), "RetractArm.right");
  EXPECT_EQ(r.owner(robot::Resource::left_arm), "RetractArm.left");
}

TEST(BimanualSim, TheBoxTakenAwayIsSensedAndTheSkillCuesAgain) {
  BimanualRig r;
  debugTrace(r);
  ASSERT_TRUE(r.untilHolding(20.0)) << "stage " << slate::toString(r.fixture->stage());
  ASSERT_EQ(r.fixture->attempts(), 1);
  sim::PersonAction take;
  take.type = sim::PersonAction::Type::take_away;
  take.object = "box";
  r.robot.person().enqueue(take);
  r.box_fixture.enabled = false;  // nobody gives the box again
  const bool lost = r.runUntil(8.0, [&] { return r.fixture->attempts() == 2; });
  trace(r);
  ASSERT_TRUE(lost) << "stage " << slate::toString(r.fixture->stage());
  EXPECT_EQ(r.fixture->lastRetry(), BimanualRetry::lost);
  EXPECT_FALSE(r.robot.person().holding(0).empty());  // the person has it
  // The palms apart (BimanualServo, 1 s), then BimanualCue again: both arms at the cue posture, waiting for
  // the box (Detect).
  r.runUntil(0.5, [] { return false; });
  EXPECT_EQ(r.fixture->stage(), slate::Stage::precondition);
  EXPECT_EQ(r.servo->lastStatus().phase, BimanualPhase::opening);
  const bool cued = r.runUntil(8.0, [&] { return r.fixture->stage() == slate::Stage::detect; });
  trace(r);
  ASSERT_TRUE(cued) << "stage " << slate::toString(r.fixture->stage());
  EXPECT_TRUE(r.fixture->cue().ok);
  EXPECT_EQ(r.owner(robot::Resource::right_arm), "PostureMove.right");
  EXPECT_EQ(r.owner(robot::Resource::left_arm), "PostureMove.left");
}

TEST(BimanualSim, TheHeldBoxFollowsThePersonAsTheyMove) {
  BimanualRig r;
  debugTrace(r);
  ASSERT_TRUE(r.untilHolding(20.0)) << "stage " << slate::toString(r.fixture->stage());
  r.runUntil(1.0, [] { return false; });
  const double before = r.servo->lastStatus().heading;
  // The person steps to their right (the robot's left): azimuth atan2(0.45, 1.2) = 0.36 rad.
  sim::PersonAction step;
  step.type = sim::PersonAction::Type::move_to;
  step.position = Vec3(1.2, 0.45, 0.0);
  step.duration = 3.0;
  r.robot.person().enqueue(step);
  r.runUntil(6.0, [] { return false; });
  trace(r);
  const BimanualServoStatus& s = r.servo->lastStatus();
  const double want = std::atan2(0.45, 1.2);
  std::printf("heading %.3f -> %.3f rad (the person at %.3f), the box at azimuth %.3f\n", before, s.heading, want,
              std::atan2(s.box_W.y(), s.box_W.x()));
  EXPECT_LT(std::abs(before), 0.1);
  EXPECT_NEAR(s.heading, want, 0.05);  // from the face PersonDetect sees (measured 7 mrad off)
  EXPECT_EQ(r.fixture->stage(), slate::Stage::success);
  EXPECT_EQ(s.phase, BimanualPhase::holding);
  EXPECT_GT(std::atan2(r.boxW().y(), r.boxW().x()), before + 0.15);  // the box turned toward them (truth)
}

TEST(BimanualSim, TicksAllocateNothing) {
  BimanualRig r;
  r.cycle();  // the process's first cycle sets up its threads
  r.hold->set(true);
  std::size_t allocations = 0;
  // From the request through the hold and the placing (the perception front end, outside the tick, may
  // allocate; so may the fixture, which is not a tick).
  bool lowered = false;
  for (int i = 0; i < 4000 && r.fixture->outcome() == BimanualOutcome::none; ++i) {
    {
      domo::test::AllocationCounter count;
      r.process->runCycles(1);
      allocations += count.allocations();
      if (count.allocations() > 0 && std::getenv("BIMANUAL_DEBUG"))
        std::printf("alloc %zu at %.2f %s %s\n", count.allocations(), r.process->now(),
                    std::string(slate::toString(r.fixture->stage())).c_str(), toString(r.servo->lastStatus().phase));
    }
    r.perception->poll();
    r.stepFixture();
    if (!lowered && r.fixture->stage() == slate::Stage::success &&
        r.servo->lastStatus().phase == BimanualPhase::holding &&
        r.box_fixture.state == examples::BoxFixture::State::released) {
      r.requestLower(true);
      lowered = true;
    }
  }
  EXPECT_EQ(r.fixture->outcome(), BimanualOutcome::placed) << toString(r.fixture->outcome());
  EXPECT_EQ(allocations, 0u);
}

TEST(BimanualParams, RejectBadValues) {
  BimanualFixtureParams p;
  EXPECT_NO_THROW(p.validate());
  p.max_attempts = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.stiffness_priority = 2.0;  // not above PostureMove's own request
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.place.speed = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  BimanualServoModuleParams s;
  EXPECT_NO_THROW(s.validate());
  s.min_box_width = std::nan("");
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

TEST(BimanualPlace, FeelsTheSurfaceWhereTheBoxStallsWithinReachAndThenOpens) {
  BimanualPlace place;
  BimanualServoStatus s;
  s.phase = BimanualPhase::holding;
  s.width = 0.23;
  s.reached = true;
  s.box_W = Vec3(0.4, 0.0, 0.25);
  place.start(0.0, 0.25);
  // The box follows the descending target for 1 s, then stalls at 0.20 m (the table).
  double t = 0.0;
  for (; t < 3.0 && place.phase() == BimanualPlace::Phase::lowering; t += 0.01) {
    s.box_W.z() = std::max(0.20, 0.25 - 0.05 * t);
    const BimanualGoal g = place.step(t, s);
    EXPECT_TRUE(g.valid);
    EXPECT_FALSE(g.open);
  }
  ASSERT_EQ(place.phase(), BimanualPlace::Phase::opening);
  // felt once the box is 3 cm above the target (0.6 s after the stall) and slow for 0.15 s
  EXPECT_NEAR(place.contactTime(), 1.0 + 0.03 / 0.05 + 0.15, 0.05);
  EXPECT_NEAR(place.contactHeight(), 0.20, 1e-9);
  const BimanualGoal g = place.step(t, s);
  EXPECT_TRUE(g.open);
  EXPECT_NEAR(g.height, 0.20, 1e-9);
  s.width = 0.23 + 0.061;  // the palms measured apart
  place.step(t + 0.5, s);
  EXPECT_EQ(place.phase(), BimanualPlace::Phase::placed);
}

TEST(BimanualPlace, AStallOutOfReachIsNotASurface) {
  BimanualPlaceParams p;
  p.max_descent = 0.2;
  BimanualPlace place(p);
  BimanualServoStatus s;
  s.reached = false;  // the arms cannot reach their targets below 0.20 m
  s.box_W = Vec3(0.4, 0.0, 0.25);
  place.start(0.0, 0.25);
  for (double t = 0.0; t < 6.0 && place.phase() == BimanualPlace::Phase::lowering; t += 0.01) {
    s.box_W.z() = std::max(0.20, 0.25 - 0.05 * t);
    place.step(t, s);
  }
  EXPECT_EQ(place.phase(), BimanualPlace::Phase::no_surface);
  EXPECT_LT(place.contactTime(), 0.0);
  // a non-finite measurement holds the last height, never a command from it
  BimanualPlace other;
  other.start(0.0, 0.25);
  s.box_W.z() = std::nan("");
  const BimanualGoal g = other.step(0.1, s);
  EXPECT_TRUE(g.valid);
  EXPECT_NEAR(g.height, 0.25, 1e-9);
}
