// The simulated shelf set-up of the surface skills (surface_rig.hpp).
#include "support/surface_rig.hpp"

#include <algorithm>
#include <cmath>

namespace domo::examples {

sim::Scenario shelfScene(const Vec3& edge, double yaw) {
  sim::Scenario s = sim::emptyScenario();
  s.name = "surface_test";
  s.seed = 11;
  s.table.enabled = true;
  s.shelf.enabled = true;
  s.shelf.position = edge;
  s.shelf.yaw = yaw;
  sim::ObjectSpec bottle = sim::objectDefaults(sim::ObjectKind::bottle);
  bottle.name = "bottle";
  bottle.position = Vec3(0.9, 0.35, -0.06);
  s.objects.push_back(bottle);
  s.background.clutter = true;
  s.background.seed = 5;
  sim::validate(s);
  return s;
}

sim::SimParams shelfSimParams(int width, int height, bool perfect_calibration) {
  sim::SimParams p;
  p.image_width = width;
  p.image_height = height;
  p.camera_rate_hz = 15.0;
  if (!perfect_calibration) p.calibration = sim::CalibrationError::realistic();
  return p;
}

TipAndHold::TipAndHold(slate::Process& p, robot::RobotBridge& bridge, skills::SurfacePlace& place,
                       const skills::PowerGrasp& grasp)
    : Module(p, "TipAndHoldFixture"),
      grasp_(raises(bridge.arbitrator(robot::Resource::right_hand), grasp, 5.0, "hold the placed object")) {
  tip_ = writes(place.tipWire());
  addThread("feed", 10, [this] {
    if (tip_valid) tip_.write(skills::ObjectTip{Stamped<Vec3>{now(), Status::ok, tip_H}});
    if (hold) grasp_.raise();
  });
}

SurfaceRig::SurfaceRig(const sim::Scenario& sc, const sim::SimParams& sim_params, skills::SurfaceSkillsParams params)
    : scenario(sc), robot(sc, sim_params), kit(robot.robotModel()) {
  clock = SteppedClock(robot.timeNs());
  clock.attach(robot);
  slate::ProcessParams pp;
  pp.trace_capacity = 0;
  process = std::make_unique<slate::Process>(clock, pp);
  bridge = std::make_unique<robot::RobotBridge>(*process, robot);
  s = skills::SurfaceSkills::declare(*process, *bridge, kit, percepts, params);
  test = &process->add<skills::TaskRequest>("TestRequest", *s.task, *s.surface_test);
  place_request = &process->add<skills::TaskRequest>("PlaceRequest", *s.task, *s.surface_place);
  feed = &process->add<TipAndHold>(*bridge, *s.surface_place, *s.power_grasp);
  runner = std::make_unique<skills::ShelfPerceptionRunner>(robot, detector, percepts);
  process->start();
}

void SurfaceRig::cycle() {
  process->runCycles(1);
  runner->poll();
  if (after_cycle) after_cycle();
}

std::string SurfaceRig::owner(robot::Resource r) const { return bridge->ownerName(r); }

bool SurfaceRig::surfaceTest(double seconds) {
  const skills::SurfaceTest& t = *s.surface_test;
  const unsigned before = t.successes();
  test->set(true);
  const bool done = runUntil([&] { return t.successes() + t.failures() > 0; }, seconds);
  test->set(false);
  if (!done || t.successes() == before) return false;
  return runUntil([&] { return s.retract->status().value().phase == skills::MotorPhase::arrived; }, 6.0);
}

bool SurfaceRig::putInHand(const std::string& object, double radius, double shift) {
  const Iso3 palm = robot.bodyPose("right_palm");
  Iso3 T = Iso3::Identity();
  T.linear() = palm.rotation() * Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitX()).toRotationMatrix();
  T.translation() = robot.graspPoint(body::Side::right, radius) + shift * T.linear().col(2);
  robot.setObjectPose(object, T);
  robot.fixObjectToPalm(object, body::Side::right, true);
  feed->hold = true;
  run(1.0);
  robot.fixObjectToPalm(object, body::Side::right, false);
  run(0.5);
  feed->hold = false;
  return s.grasp->output().value().grasped && robot.objectInHand(object, body::Side::right);
}

Vec3 SurfaceRig::inHand(const Vec3& p_W) const {
  const body::ArmModel& arm = kit.arm(body::Side::right).arm();
  return arm.handPose(skills::measuredArm(*bridge, body::Side::right)).inverse() * p_W;
}

bool SurfaceRig::place(const Vec3& tip_H, double seconds, double settle) {
  const skills::SurfacePlace& p = *s.surface_place;
  const unsigned before = p.successes();
  feed->tip_H = tip_H;
  feed->tip_valid = true;
  place_request->set(true);
  const bool done = runUntil([&] { return p.successes() + p.failures() > 0; }, seconds);
  place_request->set(false);
  feed->tip_valid = false;
  run(settle);
  return done && p.successes() > before;
}

double SurfaceRig::tiltDeg(const std::string& object) const {
  return std::acos(std::clamp(robot.objectPose(object).linear().col(2).z(), -1.0, 1.0)) * 180.0 / M_PI;
}

bool SurfaceRig::onTheBoard(const std::string& object) const {
  const Vec3 d = robot.objectPose(object).translation() - scenario.shelf.position;
  const Vec3 in(std::cos(scenario.shelf.yaw), std::sin(scenario.shelf.yaw), 0.0);
  const double along = d.dot(in), across = d.dot(Vec3::UnitZ().cross(in));
  return along > 0.0 && along < scenario.shelf.depth && std::abs(across) < 0.5 * scenario.shelf.width && d.z() > -0.01;
}

}  // namespace domo::examples
