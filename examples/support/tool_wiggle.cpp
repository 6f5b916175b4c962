#include "support/tool_wiggle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "domo/kinematics/canonical_postures.hpp"
#include "domo/kinematics/head_controller.hpp"
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/hand_commands.hpp"
#include "support/grasp_setup.hpp"

namespace domo::examples {

sim::Scenario toolScenario(const std::string& kind, double diameter, double bend) {
  std::string size = diameter > 0.0 ? R"(, "diameter": )" + std::to_string(diameter) : std::string();
  if (bend >= 0.0) size += R"(, "bend": )" + std::to_string(bend);
  const std::string js = R"({"table": {"enabled": false}, "shelf": {"enabled": false},
    "background": {"clutter": true, "seed": 8},
    "objects": [{"name": "tool", "kind": ")" +
                         kind + R"(", "position": [0.5, -0.3, 0.3])" + size + "}]}";
  return sim::parseScenario(js, "tool_" + kind);
}

actuation::JointArray<double> presentationPosture(const kinematics::BodyKit& kit, const Vec3& wrist_W,
                                                  const Vec2& wrist, const Vec3& gaze_H) {
  const kinematics::ArmKit& ak = kit.arm(body::Side::right);
  const kinematics::IkSolution sol = kinematics::solveAtNearestPosture(ak.ik(), ak.postures(), wrist_W, wrist);
  actuation::JointArray<double> q{};
  for (int i = 0; i < 6; ++i) q[std::size_t(i)] = sol.q[i];
  const Iso3 T_W_H = ak.arm().handPose(sol.q);
  kinematics::HeadController head(kit.model());
  kinematics::HeadVec h = kinematics::HeadVec::Zero();
  for (int k = 0; k < 300; ++k) h = head.step(h, T_W_H * gaze_H, 0.01).angle;
  for (std::size_t i = 0; i < body::kHeadDof; ++i) q[body::kHeadBegin + i] = h[Eigen::Index(i)];
  return q;
}

void fixtureToolInRightHand(sim::SimRobot& robot, const actuation::JointArray<double>& q, double radius,
                            const Mat3& tilt, double shift) {
  robot.setPosture(q);
  robot.setObjectPose("tool", acrossPalm(robot, body::Side::right, radius, tilt, shift));
  robot.fixObjectToPalm("tool", body::Side::right, true);
  actuation::JointArray<actuation::JointCommand> c{};
  for (std::size_t j = 0; j < body::kJointCount; ++j) c[j] = {q[j], 0.8, 0.0, actuation::JointMode::angle};
  const robot::HandCommand g = skills::powerGraspCommand();
  for (std::size_t k = 0; k < 4; ++k) c[body::handBegin(body::Side::right) + k] = g.joints[k];
  for (int i = 0; i < 130; ++i) {
    if (i == 80) robot.fixObjectToPalm("tool", body::Side::right, false);
    robot.setCommands(c);
    robot.run(0.01);
  }
}

WiggleFixture::WiggleFixture(slate::Process& p, robot::RobotBridge& bridge, const skills::WristWiggle& wiggler,
                             const skills::PowerGrasp& grasp, const actuation::JointArray<double>& posture,
                             bool hold_head)
    : Module(p, "WiggleFixture"),
      wiggle_(raises(bridge.arbitrator(robot::Resource::right_arm), wiggler, 5.0, "wiggle the tool")),
      grasp_(raises(bridge.arbitrator(robot::Resource::right_hand), grasp, 5.0, "hold the tool")) {
  for (std::size_t i = 0; i < body::kHeadDof; ++i)
    head_cmd_.joints[i] = robot::JointCommand{posture[body::kHeadBegin + i], 1.0, 0.0, robot::JointMode::angle};
  if (hold_head) head_ = bridge.claimHead(*this, 5.0);
  robot::RobotBridge* b = &bridge;
  addThread("fixture", 10, [this, hold_head, b] {
    if (wiggle) wiggle_.raise();
    if (hold) grasp_.raise();
    if (hold_head && hold) head_.write(head_cmd_);
    if (hold_head && !hold) release(b->arbitrator(robot::Resource::head));
  });
}

namespace {
sim::SimParams wiggleSimParams(const ToolWiggleSetup& s) {
  sim::SimParams p;
  if (s.image_width > 0) {
    p.image_width = s.image_width;
    p.image_height = s.image_width * 3 / 4;
  }
  if (!s.perfect_calibration) {
    p.calibration = sim::CalibrationError::realistic();
    p.calibration.seed = s.calibration_seed;
  }
  return p;
}
}  // namespace

ToolWiggleRig::ToolWiggleRig(const ToolWiggleSetup& s)
    : robot(s.scenario ? *s.scenario : toolScenario(s.kind, s.diameter, s.bend), wiggleSimParams(s)) {
  const actuation::JointArray<double> q = presentationPosture(kit, s.wrist_W, s.wrist, s.gaze_H);
  double radius = 0.006;
  for (const sim::ObjectSpec& o : robot.scenario().objects)
    if (o.name == "tool") radius = 0.5 * o.diameter;
  robot.setPosture(q);
  const Mat3 R_W_P = robot.bodyPose("right_palm").rotation();
  const Vec3 normal_P = R_W_P.transpose() * robot.handPose(body::Side::right).rotation().col(0);
  // acrossPalm lays the tool's z axis along R_P_T = tilt · A (A: z → x); the roll about the tool's own axis
  // is R_P_T · R_z(roll) = (tilt · A R_z(roll) Aᵀ) · A.
  const Mat3 A = Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitX()).toRotationMatrix();
  const Mat3 roll = A * Eigen::AngleAxisd(s.roll, Vec3::UnitZ()).toRotationMatrix() * A.transpose();
  const Mat3 tilt = Eigen::AngleAxisd(s.tilt, normal_P.normalized()).toRotationMatrix() * roll;
  fixtureToolInRightHand(robot, q, radius, tilt, s.shift);
  clock = SteppedClock(robot.timeNs());
  clock.attach(robot);
  process = std::make_unique<slate::Process>(clock);
  bridge = std::make_unique<robot::RobotBridge>(*process, robot);
  const skills::BodyModules body = skills::BodyModules::declare(*process, *bridge, kit);
  const skills::ArmPrimitives right = skills::ArmPrimitives::declare(*process, body, body::Side::right);
  skills::WristWiggleParams w = s.wiggle;
  w.camera = robot.eyeIntrinsics();
  slate::Wire<skills::ObjectTip>* prior = nullptr;
  if (!s.prior_category.empty()) {
    priors = skills::shippedTipPriors();
    tip_priors = &process->add<skills::TipPriors>(body::Side::right, priors);
    if (!tip_priors->setCategory(s.prior_category))
      throw std::invalid_argument("ToolWiggleSetup.prior_category: no shipped prior for '" + s.prior_category + "'");
    prior = &tip_priors->output();
  }
  wiggle = &process->add<skills::WristWiggle>(body, body::Side::right, w, prior);
  estimate = &process->add<skills::TipEstimate>(body::Side::right, wiggle->wiggleStatus(), requests, results,
                                                skills::TipEstimateParams{}, prior);
  fixture = &process->add<WiggleFixture>(*bridge, *wiggle, right.power_grasp, q, s.hold_head);
  perception = std::make_unique<skills::TipPerception>(robot, robot.robotModel(), body::Side::right, requests, results,
                                                       s.perception);
  if (s.add_modules) s.add_modules(*this, body, right);
  process->start();
}

Vec3 ToolWiggleRig::trueTipH() const {
  return robot.handPose(body::Side::right).inverse(Eigen::Isometry) * robot.objectFeaturePoint("tool");
}

void ToolWiggleRig::cycle() {
  process->runCycles(1);
  perception->poll();
  const std::int64_t fi = robot.latestFrameIndex(robot::Eye::right);
  if (!true_px_.count(fi)) {
    const vision::PinholeCamera cam(robot.trueEyeIntrinsics(robot::Eye::right));
    const Vec3 tip_C = robot.cameraPose(robot::Eye::right).inverse(Eigen::Isometry) * robot.objectFeaturePoint("tool");
    if (const auto k = cam.project(tip_C)) true_px_[fi] = *k;
  }
}

int ToolWiggleRig::detectionsNearTheTip(double radius) const {
  int n = 0;
  for (const skills::TipDetectionRecord& d : perception->detections()) {
    const auto it = true_px_.find(d.frame);
    if (it != true_px_.end() && (d.observation.pixel - it->second).norm() < radius) ++n;
  }
  return n;
}

double ToolWiggleRig::wiggleUntilEstimated(double seconds) {
  for (int i = 0; i < 30; ++i) cycle();
  const Vec3 wrist0 = robot.bodyPose("right_wrist_roll_link").translation();
  double worst = 0.0;
  fixture->wiggle = true;
  const std::uint32_t before = estimate->latest().sequence;
  for (int i = 0; i < static_cast<int>(std::lround(seconds * 100)) && estimate->latest().sequence == before; ++i) {
    cycle();
    worst = std::max(worst, (robot.bodyPose("right_wrist_roll_link").translation() - wrist0).norm());
  }
  fixture->wiggle = false;
  // A wiggle that ended before enough detections: TipEstimate closes the collection, the front end
  // estimates from what it has (or reports too few).
  for (int i = 0; i < 10 && estimate->latest().sequence == before; ++i) cycle();
  return worst;
}

}  // namespace domo::examples
