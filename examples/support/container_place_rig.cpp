#include "support/container_place_rig.hpp"

#include <cmath>

#include "support/grasp_setup.hpp"

namespace domo::examples {

namespace {

sim::Scenario placeScenario(const ContainerPlaceSetup& s) {
  const std::string js = R"({"table": {"enabled": true, "position": [0.66, 0.0, )" + std::to_string(s.table_z) +
                         R"(]}, "shelf": {"enabled": false},
    "background": {"clutter": true, "seed": 8},
    "objects": [{"name": "tool", "kind": ")" +
                         s.container + R"(", "position": [0.5, -0.3, 0.3], "mass": )" +
                         std::to_string(s.container_mass) + "}]}";
  return sim::parseScenario(js, "place_" + s.container);
}

/// Fixture: the wrist angles at wrist_W whose palm frame's x axis (the grasped object's axis, acrossPalm)
/// points most nearly up, on the simulator's posture.
Vec2 uprightWrist(const sim::Scenario& scenario, const Vec3& wrist_W) {
  sim::SimRobot robot(scenario, physicsOnlyParams());
  const kinematics::BodyKit kit(robot.robotModel());
  const body::ArmModel& arm = kit.arm(body::Side::right).arm();
  const body::ArmModel::ArmVec lo = arm.lowerLimits(), hi = arm.upperLimits();
  Vec2 best(0.0, 0.0);
  double up = -2.0;
  for (int i = 0; i <= 12; ++i) {
    for (int j = 0; j <= 12; ++j) {
      const Vec2 w(lo[4] + (hi[4] - lo[4]) * i / 12.0, lo[5] + (hi[5] - lo[5]) * j / 12.0);
      robot.setPosture(presentationPosture(kit, wrist_W, w, Vec3::Zero()));
      const double z = robot.bodyPose("right_palm").rotation()(2, 0);
      if (z > up) {
        up = z;
        best = w;
      }
    }
  }
  return best;
}

}  // namespace

ToolWiggleSetup ContainerPlaceRig::wiggleSetup(const ContainerPlaceSetup& s) {
  ToolWiggleSetup w;
  w.kind = s.container;
  w.scenario = placeScenario(s);
  w.calibration_seed = s.calibration_seed;
  w.perfect_calibration = s.perfect_calibration;
  w.shift = 0.0;
  w.wrist_W = s.wrist_W;
  w.wrist = uprightWrist(*w.scenario, s.wrist_W);
  w.gaze_H = Vec3(0.05, 0.0, 0.05);
  w.add_modules = [this](ToolWiggleRig& r, const skills::BodyModules& body, const skills::ArmPrimitives& right) {
    using namespace skills;
    // The fixture's prior: the true rim centre in the true {H} after the grasp, plus prior_error.
    setup.params.opening_H =
        r.robot.handPose(body::Side::right).inverse(Eigen::Isometry) * r.robot.objectFeaturePoint("tool") +
        setup.prior_error;
    for (const sim::ObjectSpec& o : r.robot.scenario().objects)
      if (o.name == "tool") setup.params.opening_radius = 0.5 * o.diameter;
    PostureMoveParams mp;
    mp.arrived_tolerance = 0.1;
    move = &r.process->add<PostureMove>(body, body::Side::right, mp);
    WatchHandParams wp;
    wp.head.reference_width = r.robot.eyeIntrinsics().width;
    watch = &r.process->add<WatchHand>(*r.bridge, r.kit.arm(body::Side::right), wp);
    lower = &r.process->add<CompliantLowerModule>(body, body::Side::right, setup.lower);
    place = &r.process->add<ContainerPlace>(ContainerPlaceModules{right, *move, *lower, *watch, openings, search},
                                            setup.params);
    request_module = &r.process->add<TaskRequest>("PlaceRequest", right.task, *place);
    grasp = &right.grasp.output();
  };
  return w;
}

ContainerPlaceRig::ContainerPlaceRig(const ContainerPlaceSetup& s) : setup(s), rig(wiggleSetup(setup)) {
  detector = std::make_unique<skills::OpeningDetector>(setup.detector);
  opening_runner = std::make_unique<skills::OpeningPerceptionRunner>(rig.robot, *detector, search, openings);
}

void ContainerPlaceRig::cycle() {
  rig.cycle();
  opening_runner->poll();
  if (after_cycle) after_cycle();
}

bool ContainerPlaceRig::request() {
  request_module->set(true);
  const bool started = runUntil(2.0, [&] { return place->stage() == slate::Stage::compensatory; });
  rig.fixture->hold = false;
  return started;
}

bool ContainerPlaceRig::untilOutcome(double seconds) {
  return runUntil(seconds, [&] { return place->outcome() != skills::ContainerPlaceOutcome::none; });
}

double ContainerPlaceRig::containerTilt() const {
  return std::acos(std::min(1.0, rig.robot.objectPose("tool").linear()(2, 2)));
}

double ContainerPlaceRig::heightAboveTable() const {
  double length = 0.0;
  for (const sim::ObjectSpec& o : rig.robot.scenario().objects)
    if (o.name == "tool") length = o.length;
  return rig.robot.objectPose("tool").translation().z() - 0.5 * length - setup.table_z;
}

std::string ContainerPlaceRig::armOwner() const { return rig.bridge->ownerName(robot::Resource::right_arm); }

}  // namespace domo::examples
