#include "support/bimanual_rig.hpp"

#include <stdexcept>

#include "domo/core/data_path.hpp"
#include "domo/sim/calibration.hpp"
#include "domo/sim/scenario.hpp"

namespace domo::examples {

namespace {
sim::Scenario boxScenario(const BimanualSetup& setup) {
  sim::Scenario s = sim::loadScenario(dataPath("sim/scenarios/bimanual_box.json"));
  s.person.script.clear();  // the callers enqueue what the person does
  for (sim::ObjectSpec& o : s.objects) {
    if (o.name != setup.box) continue;
    if (setup.box_size.minCoeff() > 0.0) {
      o.size = setup.box_size;
      o.position.z() = s.table.position.z() + 0.5 * o.size.z();  // on the table
    }
    if (setup.box_mass > 0.0) o.mass = setup.box_mass;
  }
  return s;
}
sim::SimParams boxSimParams(const BimanualSetup& s) {
  sim::SimParams p;
  p.image_width = s.image_width;
  p.image_height = s.image_width * 3 / 4;
  p.camera_rate_hz = 15.0;
  if (s.realistic_calibration) p.calibration = sim::CalibrationError::realistic();
  return p;
}
skills::PersonDetectorParams detectorParams(const sim::SimRobot& r, std::uint64_t seed) {
  skills::PersonDetectorParams p;
  p.ses_origin_W = skills::egoSphereOrigin(r.robotModel());
  p.seed = seed;
  return p;
}
}  // namespace

BimanualRig::BimanualRig(const BimanualSetup& s)
    : setup(s), robot(boxScenario(s), boxSimParams(s)), kit(robot.robotModel()) {
  if (!robot.scenario().findObject(setup.box)) throw std::invalid_argument("BimanualRig: no object " + setup.box);
  clock.attach(robot);
  process = std::make_unique<slate::Process>(clock);
  bridge = std::make_unique<robot::RobotBridge>(*process, robot);
  body = std::make_unique<skills::BodyModules>(skills::BodyModules::declare(*process, *bridge, kit));
  right = std::make_unique<skills::ArmPrimitives>(skills::ArmPrimitives::declare(*process, *body, body::Side::right));
  left = std::make_unique<skills::ArmPrimitives>(skills::ArmPrimitives::declare(*process, *body, body::Side::left));
  chapter8 = skills::CooperativeSkills::declare(*process, *body, *right, percepts);
  skills::BimanualSkillsParams bp;
  bp.servo = setup.servo;
  bp.fixture = setup.fixture;
  const skills::BimanualSkills b =
      skills::BimanualSkills::declare(*process, *body, *right, *left, chapter8.person_detect->output(), bp);
  right_move = b.right_move;
  left_move = b.left_move;
  servo = b.servo;
  fixture = b.fixture;
  hold = &process->add<skills::TaskRequest>("HoldRequest", right->task, *fixture);
  lower = &process->add<skills::TaskRequest>("LowerRequest", left->task, *fixture);
  detector = std::make_unique<skills::PersonDetector>(detectorParams(robot, robot.scenario().seed));
  perception = std::make_unique<skills::PerceptionRunner>(robot, *detector, percepts);
  process->start();
}

BimanualRig::~BimanualRig() = default;

void BimanualRig::cycle() {
  process->runCycles(1);
  perception->poll();
  stepFixture();
  if (after_cycle) after_cycle();
}

void BimanualRig::stepFixture() {
  box_fixture.step(robot, *fixture, *servo, BoxFixtureParams{setup.box, setup.release_after, setup.press, setup.below},
                   process->now());
}

bool BimanualRig::untilHolding(double seconds) {
  hold->set(true);
  return runUntil(seconds, [&] {
    return box_fixture.state == BoxFixture::State::released && fixture->stage() == slate::Stage::success;
  });
}

Vec3 BimanualRig::boxW() const { return robot.objectPose(setup.box).translation(); }

Vec3 BimanualRig::boxFromPalms() const {
  const Vec3 pr = robot.handPose(body::Side::right) * servo->palmPoint(body::Side::right);
  const Vec3 pl = robot.handPose(body::Side::left) * servo->palmPoint(body::Side::left);
  return boxW() - 0.5 * (pr + pl);
}

std::string BimanualRig::owner(robot::Resource r) const { return bridge->ownerName(r); }

}  // namespace domo::examples
