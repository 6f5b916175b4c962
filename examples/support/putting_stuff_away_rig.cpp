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

skills::SwitchHandsParams PuttingStuffAwayRig::bottleSwitchParams() {
  skills::SwitchHandsParams p;
  p.grip_from_tip = 0.02;
  return p;
}

PuttingStuffAwayRig::PuttingStuffAwayRig(const sim::Scenario& sc, const sim::SimParams& sim_params,
                                         skills::PuttingStuffAwayParams params, const std::string& object_name,
                                         std::size_t trace, body::Side place_side,
                                         const skills::SwitchHandsParams& switch_params)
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
  // The prior knowledge: "the object handed over is a bottle of length L" (no TipEstimate).
  skills::GraspTipPriorParams tip;
  tip.object_length = scenario.findObject(object)->length;
  if (place_side == body::Side::right) {
    place = arm.get();
    s = skills::SurfaceSkills::declare(*process, *body, *arm, shelf_percepts);
    skill = &skills::PuttingStuffAway::declare(*process, *arm, c, s, params, tip);
  } else {
    left = std::make_unique<skills::ArmPrimitives>(skills::ArmPrimitives::declare(*process, *body, body::Side::left));
    place = left.get();
    s = skills::SurfaceSkills::declare(*process, *body, *left, shelf_percepts);
    take_tip = &process->add<skills::GraspTipPrior>(*arm, nullptr, tip);  // SwitchHands' x̂_t
    skills::PostureMoveParams hp;
    hp.arrived_tolerance = 0.1;  // the holder's wrist sags under the object (as switch_hands_rig)
    holder_move = &process->add<skills::PostureMove>(*body, body::Side::right, hp);
    receiver_move = &process->add<skills::PostureMove>(*body, body::Side::left);
    skills::TipServoParams pp = skills::palmServoParams();
    pp.pose.controller.sigma = 0.002;
    palm = &process->add<skills::PalmServo>(*body, body::Side::left, palm_sightings, robot.eyeIntrinsics(), pp);
    skills::WatchHandParams wp;
    wp.head.reference_width = robot.eyeIntrinsics().width;
    watch = &process->add<skills::WatchHand>(*bridge, kit.arm(body::Side::left), wp);
    lower = &process->add<skills::CompliantLowerModule>(*body, body::Side::left);
    sw = &process->add<skills::SwitchHands>(skills::SwitchHandsModules{*arm, *left, take_tip->output(), *holder_move,
                                                                       *receiver_move, *palm, *watch, *lower},
                                            switch_params);
    skill = &skills::PuttingStuffAway::declare(*process, *arm, c, *left, s, *sw, *take_tip, params, tip);
    skills::PalmDetectorParams dp;
    dp.side = body::Side::left;
    palm_detector = std::make_unique<skills::PalmDetector>(robot.robotModel(), dp);
    palm_runner = std::make_unique<skills::PalmPerceptionRunner>(robot, *palm_detector, palm_sightings);
  }
  request = &process->add<skills::TaskRequest>("ShelfRequest", place->task, *skill);
  shelf_runner = std::make_unique<skills::ShelfPerceptionRunner>(robot, shelf_detector, shelf_percepts);
  skills::PersonDetectorParams dp;
  dp.ses_origin_W = skills::egoSphereOrigin(robot.robotModel());
  dp.seed = scenario.seed;
  person_detector = std::make_unique<skills::PersonDetector>(dp);
  person_runner = std::make_unique<skills::PerceptionRunner>(robot, *person_detector, person_percepts);
  presentation.timeout = 30.0;
  process->start();
}

void PuttingStuffAwayRig::perceive() {
  person_runner->poll();  // both runners read the right eye's newest frame
  shelf_runner->poll();
  if (palm_runner) palm_runner->poll();
  // The person answers AssistedGrasp's cue (its hand offered toward them) by holding the object out.
  const slate::Stage g = c.assisted_grasp->stage();
  if (person_answers && (g == slate::Stage::precondition || g == slate::Stage::detect) && robot.person().idle()) {
    const bool right = robot.person().holding(0) == object, left = robot.person().holding(1) == object;
    if (right || left) {
      sim::PersonAction hand_over = presentation;
      hand_over.type = sim::PersonAction::Type::hand_over;
      hand_over.object = object;
      hand_over.hand = right ? "right" : "left";
      hand_over.side = "right";
      robot.person().enqueue(hand_over);  // the orientation error drawn from N(0, σ), §8.3.1: σ ≈ 9°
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
