#include "support/container_rig.hpp"

#include <cmath>

namespace domo::examples {

sim::Scenario containerScenario(const std::string& kind, double diameter, const std::string& container_kind,
                                const Vec2& container_xy, double table_z, double container_mass) {
  sim::ObjectSpec c = sim::objectDefaults(*sim::objectKindFromString(container_kind));
  const std::string mass = container_mass > 0.0 ? R"(, "mass": )" + std::to_string(container_mass) : std::string();
  const std::string size = diameter > 0.0 ? R"(, "diameter": )" + std::to_string(diameter) : std::string();
  const double z = table_z + 0.5 * c.length;  // the container's frame is at its middle
  const std::string js = R"({"table": {"enabled": true, "position": [0.66, 0.0, )" + std::to_string(table_z) +
                         R"(]}, "shelf": {"enabled": false},
    "background": {"clutter": true, "seed": 8},
    "objects": [{"name": "tool", "kind": ")" +
                         kind + R"(", "position": [0.5, -0.3, 0.3])" + size + R"(},
                {"name": "container", "kind": ")" +
                         container_kind + R"(", "position": [)" + std::to_string(container_xy.x()) + ", " +
                         std::to_string(container_xy.y()) + ", " + std::to_string(z) + "]" + mass + "}]}";
  return sim::parseScenario(js, "container_" + container_kind);
}

ToolWiggleSetup ContainerRig::wiggleSetup(const ContainerSetup& s) {
  ToolWiggleSetup w;
  w.kind = s.kind;
  w.diameter = s.diameter;
  w.scenario = containerScenario(s.kind, s.diameter, s.container, s.container_xy, s.table_z, s.container_mass);
  w.calibration_seed = s.calibration_seed;
  w.perfect_calibration = s.perfect_calibration;
  w.shift = s.shift;
  w.tilt = s.tilt;
  w.add_modules = [this](ToolWiggleRig& r, const skills::BodyModules& body, const skills::ArmPrimitives& right) {
    using namespace skills;
    PostureMoveParams mp;
    mp.arrived_tolerance = 0.1;  // the wrist sags under the utensil (as SwitchHands' holder)
    move = &r.process->add<PostureMove>(body, body::Side::right, mp);
    pose = &r.process->add<TipPoseModule>(body, body::Side::right, r.estimate->output(), setup.pose);
    WatchHandParams wp;
    wp.head.reference_width = r.robot.eyeIntrinsics().width;
    watch = &r.process->add<WatchHand>(*r.bridge, r.kit.arm(body::Side::right), wp);
    lower = &r.process->add<CompliantLowerModule>(body, body::Side::right, setup.lower);
    insert = &r.process->add<ContainerInsert>(
        ContainerInsertModules{right, r.estimate->output(), *move, *r.wiggle, *pose, *watch, *lower, openings, search},
        setup.params);
    request_module = &r.process->add<TaskRequest>("ContainerRequest", right.task, *insert);
    grasp = &right.grasp.output();
  };
  return w;
}

namespace {
ContainerSetup withPrior(ContainerSetup s) {
  // The task's prior: the container's opening `prior_error` from its true centre, at the rim's height.
  const sim::ObjectSpec c = sim::objectDefaults(*sim::objectKindFromString(s.container));
  s.params.opening_W = Vec3(s.container_xy.x(), s.container_xy.y(), s.table_z + c.length) + s.prior_error;
  s.params.opening_radius = 0.5 * c.diameter;
  return s;
}
}  // namespace

ContainerRig::ContainerRig(const ContainerSetup& s) : setup(withPrior(s)), rig(wiggleSetup(setup)) {
  detector = std::make_unique<skills::OpeningDetector>(setup.detector);
  opening_runner = std::make_unique<skills::OpeningPerceptionRunner>(rig.robot, *detector, search, openings);
}

void ContainerRig::cycle() {
  rig.cycle();
  opening_runner->poll();
  if (after_cycle) after_cycle();
}

bool ContainerRig::estimateTip(double seconds) {
  rig.wiggleUntilEstimated(seconds);
  return rig.estimate->latest().tip_H.ok();
}

bool ContainerRig::request() {
  request_module->set(true);
  const bool started = runUntil(2.0, [&] { return insert->stage() == slate::Stage::precondition; });
  rig.fixture->hold = false;
  return started;
}

bool ContainerRig::untilOutcome(double seconds) {
  return runUntil(seconds, [&] { return insert->outcome() != skills::ContainerInsertOutcome::none; });
}

Vec3 ContainerRig::estimatedTipW() const {
  // The bridge's last measurement (reading the robot here would take the state the bridge is to read).
  const body::ArmModel::ArmVec q = rig.bridge->state().angle.head<6>();
  return rig.kit.arm(body::Side::right).arm().handPose(q) * rig.estimate->latest().tip_H.value;
}

double ContainerRig::tipDepth() const { return trueOpeningW().z() - trueTipW().z(); }

double ContainerRig::tipFromAxis() const {
  const Iso3 T = rig.robot.objectPose("container");
  const Vec3 d = trueTipW() - T.translation();
  const Vec3 a = T.linear().col(2);
  return (d - d.dot(a) * a).norm();
}

double ContainerRig::containerTilt() const {
  return std::acos(std::min(1.0, rig.robot.objectPose("container").linear()(2, 2)));
}

void ContainerRig::moveContainer(const Vec2& d) {
  Iso3 T = rig.robot.objectPose("container");
  T.translation() += Vec3(d.x(), d.y(), 0.002);
  rig.robot.setObjectPose("container", T);
}

std::string ContainerRig::armOwner() const { return rig.bridge->ownerName(robot::Resource::right_arm); }

}  // namespace domo::examples
