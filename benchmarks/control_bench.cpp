// Control speed: one 100 Hz step of each controller of the layer (thesis §7.1, §7.4, §9.2.1, §10.2.1).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "domo/body/arm_model.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/control/bimanual_servo.hpp"
#include "domo/control/camera_reach.hpp"
#include "domo/control/compliant_lower.hpp"
#include "domo/control/stiffness_requests.hpp"
#include "domo/control/virtual_spring.hpp"
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/kinematics/swivel_ik.hpp"

namespace {

using namespace domo;
using control::ArmVec;

const body::RobotModel& model() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}
const body::ArmModel& arm(body::Side s) {
  static const body::ArmModel r(model(), body::Side::right), l(model(), body::Side::left);
  return s == body::Side::right ? r : l;
}
const kinematics::SwivelIK& ik(body::Side s) {
  static const kinematics::SwivelIK r(arm(body::Side::right)), l(arm(body::Side::left));
  return s == body::Side::right ? r : l;
}
const kinematics::CanonicalPostures& postures(body::Side s) {
  static const kinematics::CanonicalPostures r =
      kinematics::CanonicalPostures::loadDefault(ik(body::Side::right), model());
  static const kinematics::CanonicalPostures l =
      kinematics::CanonicalPostures::loadDefault(ik(body::Side::left), model());
  return s == body::Side::right ? r : l;
}
const ArmVec kPosture = (ArmVec() << 0.8, 0.3, 0.1, 1.2, 0.1, -0.2).finished();

void BM_TipPoseStep(benchmark::State& state) {
  const control::TipPose tip(arm(body::Side::right));
  control::TipPoseTargets t;
  t.tip_H = Vec3(0.0, 0.0, 0.15);
  t.palm_H = Vec3(0.015, 0.0, 0.05);
  const Iso3 T = arm(body::Side::right).handPose(kPosture);
  t.tip_target_W = T * t.tip_H + Vec3(0.02, -0.01, 0.01);
  t.palm_target_W = T * t.palm_H;
  ArmVec q = kPosture;
  for (auto _ : state) {
    const control::TipPoseResult r = tip.step(q, t);
    q = r.q_next;
    benchmark::DoNotOptimize(q);
  }
}
BENCHMARK(BM_TipPoseStep);

void BM_CompliantLowerStep(benchmark::State& state) {
  control::CompliantLower lower(arm(body::Side::right));
  lower.start(kPosture);
  for (auto _ : state) {
    const control::CompliantLower::Result r = lower.step(kPosture);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_CompliantLowerStep);

void BM_CameraReachStep(benchmark::State& state) {
  control::CameraReachParams p;
  p.z_start = 0.3;
  p.z_end = 0.55;
  p.speed = 1e-6;  // stays in the reaching phase for the whole run
  control::CameraReach reach(ik(body::Side::right), postures(body::Side::right), p);
  Iso3 T_W_C = Iso3::Identity();
  // looking forward ({C} z = {W} x, image right = −y, down = −z), tilted 0.5 rad down
  T_W_C.linear() = (Mat3() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished() * rotX(-0.5);
  T_W_C.translation() = Vec3(0.095, -0.05, 0.66);
  reach.start(T_W_C, kPosture);
  for (auto _ : state) {
    const control::CameraReach::Result r = reach.step(0.01);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_CameraReachStep);

void BM_BimanualServoStep(benchmark::State& state) {
  control::BimanualServo servo(model(), ik(body::Side::right), ik(body::Side::left), postures(body::Side::right),
                               postures(body::Side::left));
  int t = 0;
  for (auto _ : state) {
    const control::BimanualServo::Result r = servo.step(kPosture, kPosture, 0.3 * std::sin(0.01 * t++), 0.01);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_BimanualServoStep);

void BM_StiffnessArbiterCycle(benchmark::State& state) {
  control::StiffnessArbiter s;
  std::array<double, body::kJointCount> kps{};
  int t = 0;
  for (auto _ : state) {
    s.requestArm(body::Side::right, 1.0, 0.3, 1);
    s.request(control::JointGroup::right_arm, 2.0 + (t++ & 1), 0.1, 2);
    s.request(control::JointGroup::left_wrist, 1.0, 0.2, 3);
    s.resolve();
    s.fill(kps);
    benchmark::DoNotOptimize(kps);
  }
}
BENCHMARK(BM_StiffnessArbiterCycle);

}  // namespace

BENCHMARK_MAIN();
