// One SEA joint on a 1 kHz rig (sea_rig.hpp): force tracking of Eq. 4.2, stiffness Kps of Eq. 4.4,
// zero-gravity mode, speed limiting, and the stability of Domo's default gains per joint group.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "domo/actuation/joint_controller.hpp"
#include "sea_rig.hpp"

namespace domo::actuation {
namespace {

using body::Joint;
using test::RigLoop;
using test::RigParams;
using test::SeaRig;

JointParams elbow() { return domoJointParams(Joint::right_elbow_pitch); }

// --- Force tracking (Eq. 4.2) with the link locked: the classic SEA force-control test. --------

struct TrackingResult {
  double rms_error = 0.0;  // [N]
  double max_error = 0.0;  // [N]
};

TEST(SeaRigForce, StepResponse) {
  const JointParams p = elbow();
  SeaRig rig(p.sea, RigParams{});
  rig.place(0.0, false);
  rig.lock(0.0);
  SeaForceLoop loop(p.force, 1e-3, p.sea.max_force);
  const double fd = 200.0;  // N, a quarter of the stall force
  double peak = 0.0, t90 = -1.0;
  std::vector<double> settled;
  for (int k = 0; k < 500; ++k) {
    const double f = loop.step(fd, rig.springForce());
    rig.advance(f * p.sea.lever_arm, 1e-3);
    const double fs = rig.springForce();
    peak = std::max(peak, fs);
    if (t90 < 0.0 && fs >= 0.9 * fd) t90 = (k + 1) * 1e-3;
    if (k >= 300) settled.push_back(fs);
  }
  double mean = 0.0;
  for (double v : settled) mean += v;
  mean /= static_cast<double>(settled.size());
  const double overshoot = (peak - fd) / fd;
  const double steady_error = std::abs(mean - fd) / fd;
  std::printf("force step 0 -> %.0f N: 90%% rise %.1f ms, overshoot %.1f %%, steady-state error %.2f %%\n", fd,
              t90 * 1e3, overshoot * 100.0, steady_error * 100.0);
  RecordProperty("rise_time_ms", std::to_string(t90 * 1e3));
  EXPECT_GT(t90, 0.0);
  EXPECT_LT(t90, 0.030);          // well inside the force-loop bandwidth (~28 Hz)
  EXPECT_LT(overshoot, 0.15);     // ζ ≈ 0.7 by design
  EXPECT_LT(steady_error, 0.01);  // the drive's Coulomb friction / (1 + Kfp)
}

TrackingResult trackSine(double frequency_hz, double amplitude, double offset) {
  const JointParams p = elbow();
  SeaRig rig(p.sea, RigParams{});
  rig.place(0.0, false);
  rig.lock(0.0);
  SeaForceLoop loop(p.force, 1e-3, p.sea.max_force);
  TrackingResult r;
  double sum_sq = 0.0;
  int n = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 1e-3;
    const double fd = offset + amplitude * std::sin(2.0 * M_PI * frequency_hz * t);
    const double f = loop.step(fd, rig.springForce());
    rig.advance(f * p.sea.lever_arm, 1e-3);
    if (t >= 1.0) {  // after the start transient; compare with the desired force at the sample time
      const double fd_next = offset + amplitude * std::sin(2.0 * M_PI * frequency_hz * (t + 1e-3));
      const double e = rig.springForce() - fd_next;
      sum_sq += e * e;
      r.max_error = std::max(r.max_error, std::abs(e));
      ++n;
    }
  }
  r.rms_error = std::sqrt(sum_sq / n);
  return r;
}

TEST(SeaRigForce, SinusoidTracking) {
  const TrackingResult slow = trackSine(1.0, 100.0, 150.0);
  const TrackingResult fast = trackSine(5.0, 100.0, 150.0);
  std::printf("force sine 100 N amplitude: 1 Hz rms %.2f N (max %.2f), 5 Hz rms %.2f N (max %.2f)\n", slow.rms_error,
              slow.max_error, fast.rms_error, fast.max_error);
  EXPECT_LT(slow.rms_error, 3.0);   // < 3 % of the amplitude at 1 Hz
  EXPECT_LT(fast.rms_error, 15.0);  // < 15 % at 5 Hz
  EXPECT_GT(fast.rms_error, slow.rms_error);
}

// --- Eq. 4.4 stiffness on the rig ---------------------------------------------------------------

// Settle at θ0 with the link held, then displace the held link by δ: the restoring torque (spring
// torque beyond the gravity compensation) after T is Kps (Kpp δ + Kpi δ T), proportional to Kps.
double restoringTorque(double kps, double delta, double hold_time) {
  JointParams p = elbow();
  SeaRig rig(p.sea, RigParams{});
  const double theta0 = 0.6;
  rig.place(theta0);
  rig.lock(theta0);
  RigLoop loop(p, rig);
  const JointCommand cmd{theta0, kps, 0.0, JointMode::angle};
  for (int k = 0; k < 300; ++k) loop.tick(cmd);
  rig.lock(theta0 + delta);
  const int n = static_cast<int>(std::lround(hold_time / 1e-3));
  for (int k = 0; k < n; ++k) loop.tick(cmd);
  return rig.springTorque() + rig.gravity();  // the net torque on the link beyond holding gravity
}

TEST(SeaRigStiffness, RestoringTorqueIsProportionalToKps) {
  const JointParams p = elbow();
  const double delta = 0.1, hold = 0.5;
  const double full = restoringTorque(1.0, delta, hold);
  // Expected from Eq. 4.4 with Ep = −δ held for T: −(Kpp δ + Kpi δ T) (δ T < Kbi here).
  const double expected = -(p.angle.kpp * delta + p.angle.kpi * delta * hold);
  std::printf("restoring torque at Kps = 1 for δ = %.2f rad: %.3f N m (Eq. 4.4: %.3f)\n", delta, full, expected);
  EXPECT_NEAR(full, expected, 0.03 * std::abs(expected));
  for (double kps : {0.75, 0.5, 0.25, 0.1}) {
    const double tau = restoringTorque(kps, delta, hold);
    std::printf("  Kps = %.2f: %.3f N m, ratio to Kps = 1: %.3f\n", kps, tau, tau / full);
    EXPECT_NEAR(tau / full, kps, 0.02) << kps;
  }
  EXPECT_NEAR(restoringTorque(0.0, delta, hold), 0.0, 0.02 * std::abs(full));
}

// --- Zero-gravity mode (Kps = 0) ----------------------------------------------------------------

struct PushResult {
  double before, after_push, end;
};

PushResult push(bool compensate_gravity) {
  const JointParams p = elbow();
  RigParams rp;
  rp.link_damping = 0.3;  // a cable-driven joint's friction (ours)
  rp.link_coulomb = 0.1;
  SeaRig rig(p.sea, rp);
  rig.place(0.8);
  RigLoop loop(p, rig);
  const JointCommand cmd{0.8, 0.0, 0.0, JointMode::angle};  // Kps = 0: zero-gravity mode
  for (int k = 0; k < 200; ++k) loop.tick(cmd, 0.0, compensate_gravity);
  PushResult r{rig.angle(), 0.0, 0.0};
  for (int k = 0; k < 300; ++k) loop.tick(cmd, 0.5, compensate_gravity);   // push 0.5 N m for 0.3 s
  for (int k = 0; k < 1000; ++k) loop.tick(cmd, 0.0, compensate_gravity);  // let it come to rest
  r.after_push = rig.angle();
  for (int k = 0; k < 2000; ++k) loop.tick(cmd, 0.0, compensate_gravity);  // 2 s more
  r.end = rig.angle();
  return r;
}

TEST(SeaRigZeroGravity, PushedLinkStaysWhereItIsPushed) {
  const PushResult r = push(true);
  std::printf("zero-gravity: %.3f rad -> pushed to %.3f rad -> %.3f rad 2 s later\n", r.before, r.after_push, r.end);
  EXPECT_NEAR(r.before, 0.8, 0.01);         // it did not fall while waiting
  EXPECT_GT(r.after_push - r.before, 0.2);  // the push moved it (against gravity: upward)
  EXPECT_NEAR(r.end, r.after_push, 0.01);   // and it stays there
}

TEST(SeaRigZeroGravity, WithoutGravityCompensationItFalls) {
  const PushResult r = push(false);
  EXPECT_LT(r.end, 0.3);  // the same run with G = 0 drops toward hanging (θ = 0)
}

// --- Speed limiting and the default gains -------------------------------------------------------

TEST(SeaRigSpeedLimit, JointVelocityStaysNearTheLimit) {
  const JointParams p = elbow();
  SeaRig rig(p.sea, RigParams{});
  rig.place(0.0);
  RigLoop loop(p, rig);
  const JointCommand cmd{1.2, 1.0, 0.0, JointMode::angle};
  double vmax = 0.0;
  for (int k = 0; k < 3000; ++k) {
    loop.tick(cmd);
    vmax = std::max(vmax, std::abs(rig.velocity()));
  }
  std::printf("speed limit %.2f rad/s: peak joint speed %.3f rad/s\n", p.max_speed, vmax);
  EXPECT_LT(vmax, 1.15 * p.max_speed);
  EXPECT_GT(vmax, 0.8 * p.max_speed);
  EXPECT_NEAR(rig.angle(), 1.2, 0.01);
}

struct GroupCase {
  Joint joint;
  RigParams rig;
};

class DefaultGains : public ::testing::TestWithParam<GroupCase> {};

// Domo's default gains are stable and track a step on a representative link of each SEA group.
TEST_P(DefaultGains, StepSettlesWithoutOscillation) {
  const GroupCase& gc = GetParam();
  const JointParams p = domoJointParams(gc.joint);
  SeaRig rig(p.sea, gc.rig);
  rig.place(0.3);
  RigLoop loop(p, rig);
  const double target = 0.3 + 0.3;
  const JointCommand cmd{target, 1.0, 0.0, JointMode::angle};
  double overshoot = 0.0, late_excursion = 0.0;
  for (int k = 0; k < 4000; ++k) {
    loop.tick(cmd);
    overshoot = std::max(overshoot, rig.angle() - target);
    if (k > 3000) late_excursion = std::max(late_excursion, std::abs(rig.angle() - target));
  }
  std::printf("%s: overshoot %.4f rad, |error| in the last second <= %.4f rad\n",
              std::string(body::name(gc.joint)).c_str(), overshoot, late_excursion);
  EXPECT_LT(overshoot, 0.1 * 0.3);
  EXPECT_LT(late_excursion, 0.01);
}

RigParams link(double inertia, double gravity_moment, double damping, double coulomb, double motor_coulomb) {
  RigParams r;
  r.link_inertia = inertia;
  r.gravity_moment = gravity_moment;
  r.link_damping = damping;
  r.link_coulomb = coulomb;
  r.motor_coulomb_force = motor_coulomb;
  return r;
}

INSTANTIATE_TEST_SUITE_P(SeaRig, DefaultGains,
                         ::testing::Values(
                             // outstretched arm about the shoulder: I_link = 0.24 kg m² (Fig. 4-12), m g l ≈ 12 N m
                             GroupCase{Joint::right_shoulder_pitch, link(0.24, 12.0, 0.1, 0.1, 5.0)},
                             GroupCase{Joint::right_elbow_pitch, link(0.08, 3.2, 0.05, 0.05, 5.0)},
                             // hand (0.45 kg) about the wrist
                             GroupCase{Joint::right_wrist_pitch, link(0.004, 0.35, 0.01, 0.01, 5.0)},
                             GroupCase{Joint::right_finger0, link(5e-5, 0.01, 5e-4, 1e-4, 0.5)},
                             GroupCase{Joint::neck_pitch, link(0.03, 1.5, 0.05, 0.02, 5.0)}),
                         [](const ::testing::TestParamInfo<GroupCase>& info) {
                           return std::string(body::name(info.param.joint));
                         });

}  // namespace
}  // namespace domo::actuation
