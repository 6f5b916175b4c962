#include "support/switch_hands_rig.hpp"

#include <cmath>
#include <stdexcept>

namespace domo::examples {

FixedTip::FixedTip(slate::Process& p, slate::Wire<skills::ObjectTip>& wire) : Module(p, "FixedTip") {
  w_ = writes(wire);
  addThread("write", 10, [this] {
    if (tip.tip_H.ok()) w_.write(tip);
  });
}

ToolWiggleSetup switchHandsToolSetup(std::uint64_t seed) {
  ToolWiggleSetup s;
  s.calibration_seed = seed;
  s.kind = "mixing_spoon";
  s.diameter = 0.026;
  s.shift = 0.08;
  s.perfect_calibration = false;
  s.wrist_W = skills::SwitchHandsParams{}.holder_wrist_W;
  s.wrist = Vec2(1.2, 1.0);
  return s;
}

const std::vector<SwitchHandsObject>& switchHandsObjects() {
  // Ø 25 mm hose, 2 × 150 mm; the handles made 26 mm thick (GraspDetect's 20 mm threshold, §7.3).
  static const std::vector<SwitchHandsObject> objects = {
      {"hose_A", "hose", 0.0, 60.0, 0.0, 0.03},
      {"hose_B", "hose", 0.0, 60.0, 90.0, 0.03},
      {"hose_C", "hose", 0.0, 60.0, 180.0, 0.03},
      {"hose_D", "hose", 0.0, 60.0, 270.0, 0.03},
      {"hose_E", "hose", 0.0, 0.0, 0.0, 0.03},
      {"bottle", "bottle", 0.045, -1.0, 0.0, 0.02},
      {"paint_brush", "paint_brush", 0.026, -1.0, 0.0, 0.06},
      {"mixing_spoon", "mixing_spoon", 0.026, -1.0, 0.0, 0.08},
  };
  return objects;
}

const SwitchHandsObject& switchHandsObject(const std::string& name) {
  std::string names;
  for (const SwitchHandsObject& o : switchHandsObjects()) {
    if (name == o.name) return o;
    names += std::string(names.empty() ? "" : ", ") + o.name;
  }
  throw std::invalid_argument("unknown SwitchHands object \"" + name + "\" (one of " + names + ")");
}

ToolWiggleSetup switchHandsToolSetup(const SwitchHandsObject& object, std::uint64_t seed, double tilt,
                                     double shift_error) {
  ToolWiggleSetup t = switchHandsToolSetup(seed);
  t.kind = object.kind;
  t.diameter = object.diameter;
  t.bend = object.bend;
  t.roll = object.roll * M_PI / 180.0;
  t.tilt = tilt;
  t.shift = object.shift + shift_error;
  return t;
}

Vec3 openLoopTip() {
  ToolWiggleSetup t = switchHandsToolSetup(switchHandsObject("hose_E"), 1);
  t.perfect_calibration = true;
  const ToolWiggleRig rig(t);
  return rig.trueTipH();
}

ToolWiggleSetup SwitchHandsRig::withModules(const SwitchHandsSetup& s) {
  ToolWiggleSetup t = s.tool;
  t.add_modules = [this](ToolWiggleRig& r, const skills::BodyModules& body, const skills::ArmPrimitives& right) {
    left.emplace(skills::ArmPrimitives::declare(*r.process, body, body::Side::left));
    skills::PostureMoveParams hp;
    hp.arrived_tolerance = 0.1;  // the wrist sags ~0.06 rad under the tool at Kps 0.7
    holder_move = &r.process->add<skills::PostureMove>(body, body::Side::right, hp);
    receiver_move = &r.process->add<skills::PostureMove>(body, body::Side::left);
    skills::TipServoParams pp = skills::palmServoParams();
    pp.pose.controller.sigma = 0.002;  // as tipUseServoParams(): the default 0.003 oscillates at full reach
    palm = &r.process->add<skills::PalmServo>(body, body::Side::left, palm_sightings, r.robot.eyeIntrinsics(), pp);
    skills::WatchHandParams wp;
    wp.head.reference_width = r.robot.eyeIntrinsics().width;
    watch = &r.process->add<skills::WatchHand>(*r.bridge, r.kit.arm(body::Side::left), wp);
    lower = &r.process->add<skills::CompliantLowerModule>(body, body::Side::left, setup.lower);
    slate::Wire<skills::ObjectTip>* tip = &r.estimate->output();
    if (setup.fixed_tip) {
      tip = &r.process->wire<skills::ObjectTip>("FixedTip.Tip");
      fixed_tip = &r.process->add<FixedTip>(*tip);
    }
    sw = &r.process->add<skills::SwitchHands>(
        skills::SwitchHandsModules{right, *left, *tip, *holder_move, *receiver_move, *palm, *watch, *lower},
        setup.params);
    request_module = &r.process->add<skills::TaskRequest>("SwitchRequest", right.task, *sw);
    right_grasp = &right.grasp.output();
    right_contact = &right.contact.output();
  };
  return t;
}

SwitchHandsRig::SwitchHandsRig(const SwitchHandsSetup& s) : setup(s), rig(withModules(s)) {}

bool SwitchHandsRig::estimateTip(double seconds) {
  rig.wiggleUntilEstimated(seconds);
  return rig.estimate->latest().tip_H.ok();
}

bool SwitchHandsRig::request(double seconds) {
  request_module->set(true);
  const bool started = runUntil(seconds, [&] { return sw->stage() == slate::Stage::precondition; });
  if (started) rig.fixture->hold = false;  // the skill holds the object now (not started: the fixture still does)
  return started;
}

void SwitchHandsRig::detectPalm() {
  skills::PalmDetectorParams dp;
  dp.side = body::Side::left;
  palm_detector = std::make_unique<skills::PalmDetector>(rig.robot.robotModel(), dp);
  palm_runner = std::make_unique<skills::PalmPerceptionRunner>(rig.robot, *palm_detector, palm_sightings);
}

void SwitchHandsRig::cycle() {
  rig.cycle();
  if (palm_runner) palm_runner->poll();
  if (after_cycle) after_cycle();
}

bool SwitchHandsRig::runUntil(double seconds, const std::function<bool()>& done) {
  for (int i = 0; i < static_cast<int>(std::lround(seconds * 100)); ++i) {
    cycle();
    if (done()) return true;
  }
  return false;
}

std::string SwitchHandsRig::owner(robot::Resource r) const { return rig.bridge->ownerName(r); }

SwitchHandsScore SwitchHandsRig::score() const {
  SwitchHandsScore s;
  s.in_left = rig.robot.objectInHand("tool", body::Side::left);
  s.in_right = rig.robot.objectInHand("tool", body::Side::right);
  return s;
}

}  // namespace domo::examples
