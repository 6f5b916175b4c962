// HelpWithChores' simulated set-up (chores_rig.hpp).
#include "support/chores_rig.hpp"

#include <stdexcept>

#include "domo/core/data_path.hpp"
#include "domo/sim/calibration.hpp"
#include "domo/sim/scenario.hpp"

namespace domo::examples {

namespace {
sim::Scenario choresScenario(const ChoresSetup& setup) {
  const bool absolute = !setup.scenario.empty() && setup.scenario.front() == '/';
  sim::Scenario s = sim::loadScenario(absolute ? setup.scenario : dataPath(setup.scenario));
  if (!setup.person_script) s.person.script.clear();
  if (setup.seed >= 0) s.seed = static_cast<std::uint64_t>(setup.seed);
  return s;
}
sim::SimParams choresSimParams(const ChoresSetup& s) {
  sim::SimParams p;
  p.image_width = s.image_width;
  p.image_height = s.image_width * 3 / 4;
  p.camera_rate_hz = 15.0;
  p.render_eyes = s.render_eyes;
  p.speech_audio = s.skills.vocal.listen;  // the person's voice into the microphone
  if (s.realistic_calibration) p.calibration = sim::CalibrationError::realistic();
  return p;
}
skills::PersonDetectorParams detectorParams(const sim::SimRobot& r) {
  skills::PersonDetectorParams p;
  p.ses_origin_W = skills::egoSphereOrigin(r.robotModel());
  p.seed = r.scenario().seed;
  return p;
}
}  // namespace

ChoresRig::ChoresRig(const ChoresSetup& s)
    : setup(s), robot(choresScenario(s), choresSimParams(s)), kit(robot.robotModel()) {
  if (setup.box_fixture && !robot.scenario().findObject(setup.box.box))
    throw std::invalid_argument("ChoresRig: no object " + setup.box.box + " for the box fixture");
  if (setup.skills.vocal.listen && !robot.speechAudioEnabled())
    throw std::runtime_error("ChoresRig: the microphone has no speech audio (built without espeak-ng?)");
  clock = SteppedClock(robot.timeNs());
  clock.attach(robot);
  slate::ProcessParams pp;
  pp.name = "HelpWithChores";
  pp.trace_capacity = setup.trace_capacity;
  process = std::make_unique<slate::Process>(clock, pp);
  bridge = std::make_unique<robot::RobotBridge>(*process, robot);
  chores = std::make_unique<skills::ChoresSkills>(
      skills::ChoresSkills::declare(*process, *bridge, kit, robot, persons, shelves, setup.skills));
  if (setup.render_eyes) {
    person_detector = std::make_unique<skills::PersonDetector>(detectorParams(robot));
    person_runner = std::make_unique<skills::PerceptionRunner>(robot, *person_detector, persons);
    shelf_runner = std::make_unique<skills::ShelfPerceptionRunner>(robot, shelf_detector, shelves);
  }
  process->start();
}

ChoresRig::~ChoresRig() = default;

void ChoresRig::cycle() {
  process->runCycles(1);
  outsideTick();
}

void ChoresRig::outsideTick() {
  if (person_runner) person_runner->poll();
  if (shelf_runner) shelf_runner->poll();
  if (!setup.skills.vocal.listen) {
    for (const sim::HeardSpeech& h : robot.takeUtterances()) chores->vocal->hear(h.text);
  }
  if (setup.box_fixture) {
    box_fixture.step(robot, *chores->bimanual.fixture, *chores->bimanual.servo, setup.box, process->now());
  }
  if (after_cycle) after_cycle();
}

void ChoresRig::enqueue(const sim::PersonAction& action) { robot.person().enqueue(action); }

void ChoresRig::say(const std::string& text) {
  sim::PersonAction a;
  a.type = sim::PersonAction::Type::say;
  a.text = text;
  enqueue(a);
}

std::string ChoresRig::owner(robot::Resource r) const { return bridge->ownerName(r); }

bool ChoresRig::inRobotHand(const std::string& object, body::Side side) const {
  return robot.objectInHand(object, side);
}

bool ChoresRig::withThePerson(const std::string& object) {
  return robot.person().holding(0) == object || robot.person().holding(1) == object;
}

Vec3 ChoresRig::objectW(const std::string& object) const { return robot.objectPose(object).translation(); }

}  // namespace domo::examples
