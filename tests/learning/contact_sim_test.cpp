// ContactDetect with the shipped models on the simulated arm (thesis §7.2), on the trials of
// domo_contact_experiment (examples/support/contact_trials.hpp): scripted pushes and grabs, labelled
// by the simulation; the detectors see only the measured joints and the commanded Kps.
#include <gtest/gtest.h>

#include "domo/body/robot_model.hpp"
#include "support/contact_trials.hpp"
#include "support/grasp_setup.hpp"

using namespace domo;
using examples::ArmCondition;
using examples::ContactAction;
using examples::ContactTrialRecord;
using examples::ContactTrialSpec;

namespace {

const examples::ContactArm& contactArm() {
  static const body::RobotModel model = body::RobotModel::loadDefault();
  static const examples::ContactArm arm(model);
  return arm;
}

ContactTrialSpec push(double kps, double force, int direction, int reach) {
  ContactTrialSpec s;
  s.action = ContactAction::push;
  s.condition = ArmCondition::still;
  s.kps = kps;
  s.on_palm = true;
  s.force = force;
  s.direction = direction;
  s.reach = reach;
  s.params = examples::physicsOnlyParams();
  return s;
}

}  // namespace

TEST(ContactOnTheSimulatedArm, MotionDetectorFeelsAPushOnTheStillArmAtLowStiffness) {
  // §7.2.1: "low manipulator stiffness is used to transform contact forces in to detectable motion".
  // 20 N forward on the palm at one posture, 10 N down at another (two of the experiment's trials).
  const ContactTrialSpec specs[2] = {push(0.2, 20.0, 0, 2), push(0.2, 10.0, 5, 1)};
  for (const ContactTrialSpec& spec : specs) {
    const ContactTrialRecord r = examples::runContactTrial(contactArm(), spec);
    ASSERT_TRUE(r.stable);
    EXPECT_TRUE(r.motion.detected) << spec.force << " N: peak speed " << r.peak_speed << " excess " << r.peak_excess;
    EXPECT_LT(r.motion.latency, 0.3) << spec.force << " N";  // while the push acts, not when it ends
    EXPECT_FALSE(r.motion.before);
  }
}

TEST(ContactOnTheSimulatedArm, NoDetectorSignalsWithoutContact) {
  // The same trial with no force: the still, low-stiffness arm gives neither detector anything.
  const ContactTrialRecord r = examples::runContactTrial(contactArm(), push(0.2, 0.0, 0, 0));
  EXPECT_FALSE(r.motion.detected || r.motion.before);
  EXPECT_FALSE(r.force.detected || r.force.before);
  EXPECT_FALSE(r.combined.detected || r.combined.before);
  EXPECT_LT(r.peak_speed, 0.05);
}

TEST(ContactOnTheSimulatedArm, MotionDetectorIsSilentAboveHalfStiffness) {
  // §7.2.1: "ContactDetect ignores detections when Kps > 0.5"; the force detector feels the push.
  const ContactTrialRecord r = examples::runContactTrial(contactArm(), push(0.8, 20.0, 0, 0));
  EXPECT_FALSE(r.motion.detected);
  EXPECT_TRUE(r.force.detected);
  EXPECT_TRUE(r.combined.detected);
}

TEST(ContactOnTheSimulatedArm, ContactDetectFeelsAGrab) {
  // A person grabs the still wrist and pulls it 10 cm (the simulated person's grab_arm spring).
  ContactTrialSpec s;
  s.action = ContactAction::grab;
  s.condition = ArmCondition::still;
  s.kps = 0.5;
  s.pull = 0.10;
  s.direction = 2;  // +y
  s.duration = 1.0;
  s.reach = 3;
  s.params = examples::physicsOnlyParams();
  const ContactTrialRecord still = examples::runContactTrial(contactArm(), s);
  EXPECT_TRUE(still.combined.detected) << "peak error " << still.peak_error << " N m";
  EXPECT_LT(still.combined.latency, 0.5);
  EXPECT_GT(still.displacement, 0.03);  // the pull moved the wrist
  // And one that holds the wrist where it is while the arm reaches.
  s.condition = ArmCondition::reaching;
  s.kps = 0.8;
  s.pull = 0.0;
  const ContactTrialRecord reaching = examples::runContactTrial(contactArm(), s);
  EXPECT_TRUE(reaching.combined.detected) << "peak error " << reaching.peak_error << " N m";
  EXPECT_FALSE(reaching.combined.before);
}
