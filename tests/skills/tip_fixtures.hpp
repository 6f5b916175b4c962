#pragma once
// Test fixtures of the tip-control tests (tip_skills_sim_test.cpp), each named for what it takes from
// the simulator's truth:
//   fixtureSpoonFixedInRightHand  the mixing spoon put across the right palm and welded there (the
//                                 thesis's "rigidly grasped" spoon, §9.2.3), the arm at `posture`;
//   fixtureTrueTip                the spoon's true tip in {H} (objectFeaturePoint through the true hand
//                                 pose), what TipEstimate would estimate;
//   FixtureTipFeed                a module writing a given ObjectTip on a wire every 10 ms and raising
//                                 PowerGrasp on the right hand (the fingers close on the handle);
//   FixtureTrueTipSightings       a perfect tracker stand-in: the true tip projected through the true
//                                 camera (pose and intrinsics), with T_C_H from the forward kinematics of
//                                 the measured joints as a real front end would have it.
#include <algorithm>
#include <cstddef>

#include <gtest/gtest.h>
#include <string>

#include "domo/body/arm_model.hpp"
#include "domo/kinematics/head_controller.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/hand_modules.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/hand_eye.hpp"
#include "domo/skills/pixel_target.hpp"
#include "domo/skills/tip_modules.hpp"
#include "domo/skills/tip_percepts.hpp"
#include "domo/slate/module.hpp"
#include "support/grasp_setup.hpp"

namespace domo::skills::test {

inline sim::Scenario spoonScenario() {
  sim::Scenario sc = sim::emptyScenario();
  sc.name = "tip_control";
  sim::ObjectSpec spoon = sim::objectDefaults(sim::ObjectKind::mixing_spoon);
  spoon.name = "spoon";
  spoon.position = Vec3(0.6, -0.6, -0.5);
  sc.objects.push_back(spoon);
  return sc;
}

/// The spoon across the right palm, its handle `shift` (m) along the palm's width from the grasp point,
/// welded to the palm for the whole test (a rigid grasp); the arm and head at `q`.
inline void fixtureSpoonFixedInRightHand(sim::SimRobot& robot, const actuation::JointArray<double>& q, double shift) {
  robot.setPosture(q);
  robot.run(0.002);
  robot.setObjectPose("spoon", examples::acrossPalm(robot, body::Side::right, 0.012, Mat3::Identity(), shift));
  robot.fixObjectToPalm("spoon", body::Side::right, true);
}

/// Points the eyes at `target_W` for `seconds` (HeadController, §4.5.2), everything else held at its
/// measured angle (clamped into the joint limits); before the Slate process starts.
inline void holdArmsAndLookAt(sim::SimRobot& r, const Vec3& target_W, double seconds) {
  kinematics::HeadControllerParams hp;
  hp.reference_width = 320.0;
  kinematics::HeadController head(r.robotModel(), hp);
  const body::RobotModel& m = r.robotModel();
  auto c = r.commands();
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    const double a =
        std::clamp(r.measurements()[j].angle, m.lowerLimits()[Eigen::Index(j)], m.upperLimits()[Eigen::Index(j)]);
    c[j] = actuation::JointCommand{a, 0.8, 0.0, actuation::JointMode::angle};
  }
  for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
    kinematics::HeadVec q;
    for (std::size_t k = 0; k < body::kHeadDof; ++k)
      q[static_cast<Eigen::Index>(k)] = r.measurements()[body::kHeadBegin + k].angle;
    const kinematics::GazeCommand g = head.step(q, target_W, 0.01);
    for (std::size_t k = 0; k < body::kHeadDof; ++k) {
      double a = g.ok() && g.commanded[k] ? g.angle[static_cast<Eigen::Index>(k)] : q[static_cast<Eigen::Index>(k)];
      if (k == 2 || k == 3 || k == body::kHeadDof - 1) a = 0.0;
      const auto J = Eigen::Index(body::kHeadBegin + k);
      c[body::kHeadBegin + k] = actuation::JointCommand{std::clamp(a, m.lowerLimits()[J], m.upperLimits()[J]), 1.0, 0.0,
                                                        actuation::JointMode::angle};
    }
    const robot::CommandCheck ok = r.setCommands(c);
    ASSERT_TRUE(ok.ok()) << "joint " << ok.joint << ": " << ok.problem;
    r.run(0.01);
  }
}

/// The spoon's true tip in {H}.
inline Vec3 fixtureTrueTip(const sim::SimRobot& robot) {
  return robot.handPose(body::Side::right).inverse() * robot.objectFeaturePoint("spoon");
}

class FixtureTipFeed final : public slate::Module {
 public:
  FixtureTipFeed(slate::Process& p, robot::RobotBridge& bridge, slate::Wire<ObjectTip>& wire, const PowerGrasp& grasp)
      : Module(p, "FixtureTipFeed"),
        grasp_(raises(bridge.arbitrator(robot::Resource::right_hand), grasp, 5.0, "hold the spoon")) {
    tip_ = writes(wire);
    addThread("feed", 10, [this] {
      if (valid) tip_.write(ObjectTip{Stamped<Vec3>{now(), Status::ok, tip_H}, Mat3::Zero(), 0.0, 0, 0, sequence});
      grasp_.raise();
    });
  }
  bool valid = false;
  Vec3 tip_H = Vec3::Zero();
  std::uint32_t sequence = 1;

 private:
  slate::Raise grasp_;
  slate::Writer<ObjectTip> tip_;
};

/// Writes `target` on a tip-control module's target wire every 10 ms (what a skill raising the module does).
class TargetWriter final : public slate::Module {
 public:
  TargetWriter(slate::Process& p, std::string name, slate::Wire<TipTarget>& wire) : Module(p, std::move(name)) {
    w_ = writes(wire);
    addThread("write", 10, [this] { w_.write(target); });
  }
  TipTarget target;

 private:
  slate::Writer<TipTarget> w_;
};

/// Called between Slate cycles: a sighting per new right-eye frame.
class FixtureTrueTipSightings {
 public:
  FixtureTrueTipSightings(sim::SimRobot& robot, LatestValue<TipSighting>& out)
      : robot_(robot),
        out_(out),
        arm_(robot.robotModel(), body::Side::right),
        eyes_(robot.robotModel(), body::Side::right, robot::Eye::right) {}

  void poll() {
    const std::int64_t index = robot_.latestFrameIndex(robot::Eye::right);
    if (index == last_) return;
    last_ = index;
    robot::RobotState s;
    robot_.readState(s);
    eyes_.update(s.angle);
    const Iso3 T_W_C = eyes_.T_W_C();                     // FK of the measured head joints
    const Iso3 T_W_H = arm_.handPose(s.angle.head<6>());  // FK of the measured arm
    TipSighting t;
    t.stamp = robot_.time();
    t.frame = index;
    t.tracked = true;
    t.T_C_H = T_W_C.inverse() * T_W_H;
    const vision::PinholeCamera truth(robot_.trueEyeIntrinsics(robot::Eye::right));
    const auto px = truth.project(robot_.cameraPose(robot::Eye::right), robot_.objectFeaturePoint("spoon"));
    if (!px || !truth.inImage(*px)) return;
    t.pixel = *px;
    t.status = Status::ok;
    if (corrupt) t.pixel = Vec2(std::nan(""), t.pixel.y());
    out_.write(t);
    ++written;
  }
  bool corrupt = false;  // write NaN pixels
  int written = 0;

 private:
  sim::SimRobot& robot_;
  LatestValue<TipSighting>& out_;
  body::ArmModel arm_;
  HandEye eyes_;
  std::int64_t last_ = -1;
};

}  // namespace domo::skills::test
