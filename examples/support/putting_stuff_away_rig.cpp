// PuttingStuffAway on the simulated Domo (putting_stuff_away_rig.hpp).
#include "support/putting_stuff_away_rig.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace domo::examples {

sim::SimParams puttingStuffAwaySimParams(int width, int height, bool perfect_calibration) {
  sim::SimParams p;
  p.image_width = width;
  p.image_height = height;
  p.camera_rate_hz = 15.0;
  if (!perfect_calibration) p.calibration = sim::CalibrationError::realistic();
  return p;
}

namespace {

const sim::Scenario& checked(const sim::Scenario& s, const std::string& object) {
  const sim::ObjectSpec* spec = s.findObject(object);
  if (!s.shelf.enabled || !s.person.enabled || !spec || spec->held_by.rfind("person", 0) != 0)
    throw std::invalid_argument("PuttingStuffAwayRig: scenario '" + s.name +
                                "' needs a shelf, a person and an object named '" + object + "' they hold");
  return s;
}

}  // namespace

PuttingStuffAwayRig::PuttingStuffAwayRig(const sim::Scenario& sc, const sim::SimParams& sim_params,
                                         skills::PuttingStuffAwayParams params, const std::string& object_name,
                                         std::size_t trace)
    : scenario(checked(sc, object_name)), object(object_name), robot(scenario, sim_params), kit(robot.robotModel()) {
  clock = SteppedClock(robot.timeNs());
  clock.attach(robot);
  slate::ProcessParams pp;
  pp.trace_capacity = trace;
  process = std::make_unique<slate::Process>(clock, pp);
  bridge = std::make_unique<robot::RobotBridge>(*process, robot);
  // Both graphs on the same body modules and right-arm primitives.
  body = std::make_unique<skills::BodyModules>(skills::BodyModules::declare(*process, *bridge, kit));
  arm = std::make_unique<skills::ArmPrimitives>(skills::ArmPrimitives::declare(*process, *body, body::Side::right));
  c = skills::CooperativeSkills::declare(*process, *body, *arm, person_percepts);
  s = skills::SurfaceSkills::declare(*process, *body, *arm, shelf_percepts);
  // The prior knowledge: "the object handed over is a bottle of length L" (no TipEstimate).
  skills::GraspTipPriorParams tip;
  tip.object_length = scenario.findObject(object)->length;
  skill = &skills::PuttingStuffAway::declare(*process, *arm, c, s, params, tip);
  request = &process->add<skills::TaskRequest>("ShelfRequest", arm->task, *skill);
  shelf_runner = std::make_unique<skills::ShelfPerceptionRunner>(robot, shelf_detector, shelf_percepts);
  skills::PersonDetectorParams dp;
  dp.ses_origin_W = skills::egoSphereOrigin(robot.robotModel());
  dp.seed = scenario.seed;
  person_detector = std::make_unique<skills::PersonDetector>(dp);
  person_runner = std::make_unique<skills::PerceptionRunner>(robot, *person_detector, person_percepts);
  process->start();
}

void PuttingStuffAwayRig::perceive() {
  person_runner->poll();  // both runners read the right eye's newest frame
  shelf_runner->poll();
  // The person answers AssistedGrasp's cue (its hand offered toward them) by holding the object out.
  const slate::Stage g = c.assisted_grasp->stage();
  if (person_answers && (g == slate::Stage::precondition || g == slate::Stage::detect) && robot.person().idle()) {
    const bool right = robot.person().holding(0) == object, left = robot.person().holding(1) == object;
    if (right || left) {
      sim::PersonAction hand_over;
      hand_over.type = sim::PersonAction::Type::hand_over;
      hand_over.object = object;
      hand_over.hand = right ? "right" : "left";
      hand_over.side = "right";
      hand_over.timeout = 30.0;
      robot.person().enqueue(hand_over);  // the orientation error drawn from N(0, 9°), §8.3.1
      ++hand_overs;
    }
  }
  if (after_cycle) after_cycle();
}

void PuttingStuffAwayRig::takeAway() {
  sim::PersonAction take;
  take.type = sim::PersonAction::Type::take_away;
  take.object = object;
  take.hand = "right";
  robot.person().enqueue(take);
}

double PuttingStuffAwayRig::tiltDeg() const {
  return std::acos(std::clamp(robot.objectPose(object).linear().col(2).z(), -1.0, 1.0)) * 180.0 / M_PI;
}

bool PuttingStuffAwayRig::onTheBoard() const {
  // Where the shelf is now: its leading edge's middle from the stickers (0.6 mm above the board).
  const auto f = robot.fiducialPositions();
  const Vec3 edge = 0.5 * (f[0] + f[1]) - Vec3(0.0, 0.0, 0.0006);
  const Vec3 d = robot.objectPose(object).translation() - edge;
  const Vec3 in(std::cos(scenario.shelf.yaw), std::sin(scenario.shelf.yaw), 0.0);
  const double along = d.dot(in), across = d.dot(Vec3::UnitZ().cross(in));
  return along > 0.0 && along < scenario.shelf.depth && std::abs(across) < 0.5 * scenario.shelf.width && d.z() > -0.01;
}

}  // namespace domo::examples
