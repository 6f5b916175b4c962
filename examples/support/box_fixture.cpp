#include "support/box_fixture.hpp"

namespace domo::examples {

void BoxFixture::step(sim::SimRobot& robot, const skills::BimanualFixture& fixture,
                      const skills::BimanualServoModule& servo, const BoxFixtureParams& params, double t) {
  if (state == State::waiting && enabled && fixture.stage() == slate::Stage::detect && fixture.timeInStage() >= 0.5) {
    // The box between the palms of the cue posture, its y side across them, upright, pressed `press` into
    // the right palm, its centre `below` the palm points.
    const Vec3 pr = robot.handPose(body::Side::right) * servo.palmPoint(body::Side::right);
    const Vec3 pl = robot.handPose(body::Side::left) * servo.palmPoint(body::Side::left);
    Vec3 across = pl - pr;
    across.z() = 0.0;
    across.normalize();
    const double half = 0.5 * robot.scenario().findObject(params.box)->size.y();
    pose = Iso3::Identity();
    pose.linear().col(1) = across;
    pose.linear().col(2) = Vec3::UnitZ();
    pose.linear().col(0) = across.cross(Vec3::UnitZ());
    pose.translation() = pr + (half - params.press) * across - Vec3(0.0, 0.0, params.below);
    state = State::holding;
    held_at = t;
  }
  if (state == State::holding) {
    // Held where it was put (as a hand would) until BimanualServo holds it.
    const skills::BimanualServoStatus& s = servo.lastStatus();
    if (s.phase == skills::BimanualPhase::holding && t - s.since >= params.release_after) {
      state = State::released;
      released_at = t;
    } else {
      robot.setObjectPose(params.box, pose);
    }
  }
}

}  // namespace domo::examples
