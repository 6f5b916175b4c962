// The SEA force loop of Eq. 4.2 against hand-computed ticks.
#include "domo/actuation/force_loop.hpp"

#include <gtest/gtest.h>

namespace domo::actuation {
namespace {

ForceGains gains(double kfp, double kfd, double kff, double cutoff_hz) {
  ForceGains g;
  g.kfp = kfp;
  g.kfd = kfd;
  g.kff = kff;
  g.derivative_cutoff_hz = cutoff_hz;
  return g;
}

TEST(SeaForceLoop, Eq42AsPrintedHandComputed) {
  // Kfp = 3, Kfd = 0.032 s, no feedforward, no filter, dt = 1 ms.
  SeaForceLoop loop(gains(3.0, 0.032, 0.0, 0.0), 1e-3, 1e6);
  // Tick 1: E_f = 100 − 20 = 80, Ė_f = 0 (first tick) → F = 3·80 = 240.
  EXPECT_NEAR(loop.step(100.0, 20.0), 240.0, 1e-9);
  EXPECT_NEAR(loop.error(), 80.0, 1e-12);
  // Tick 2: E_f = 100 − 30 = 70, Ė_f = (70 − 80)/0.001 = −10000 → F = 210 − 320 = −110.
  EXPECT_NEAR(loop.step(100.0, 30.0), -110.0, 1e-9);
  EXPECT_NEAR(loop.errorRate(), -10000.0, 1e-9);
  // Tick 3: E_f = 120 − 30 = 90, Ė_f = 20/0.001 = 20000 → F = 270 + 640 = 910.
  EXPECT_NEAR(loop.step(120.0, 30.0), 910.0, 1e-9);
}

TEST(SeaForceLoop, ErrorIsMeasuredAgainstTheSpringForce) {
  // E_f = F_desired − Ks (X_motor − X_load): the loop takes the sensed spring force directly.
  const SeaModel m;
  SeaForceLoop loop(gains(2.0, 0.0, 0.0, 0.0), 1e-3, 1e6);
  const double spring = m.springForce(0.0031, 0.0030);  // 91 kN/m · 0.1 mm = 9.1 N
  EXPECT_NEAR(loop.step(50.0, spring), 2.0 * (50.0 - 9.1), 1e-9);
}

TEST(SeaForceLoop, FeedforwardAndStaticError) {
  // At rest with a fixed load the motor force equals the spring force. Eq. 4.2 as printed then
  // gives F_s = Kfp (F_d − F_s), a static error F_d/(1 + Kfp); the feedforward Kff = 1 removes it.
  const double fd = 100.0;
  SeaForceLoop printed(gains(3.0, 0.0, 0.0, 0.0), 1e-3, 1e6);
  const double fs_printed = 3.0 * fd / 4.0;  // the fixed point of F_s = 3 (F_d − F_s)
  EXPECT_NEAR(printed.step(fd, fs_printed), fs_printed, 1e-9);
  SeaForceLoop ff(gains(3.0, 0.0, 1.0, 0.0), 1e-3, 1e6);
  EXPECT_NEAR(ff.step(fd, fd), fd, 1e-9);  // at F_s = F_d the motor holds exactly F_d
}

TEST(SeaForceLoop, DerivativeFilterHandComputed) {
  // 200 Hz first-order filter at 1 kHz: α = ωc dt / (1 + ωc dt) = 1.256637 / 2.256637 = 0.556863.
  SeaForceLoop loop(gains(0.0, 1.0, 0.0, 200.0), 1e-3, 1e6);
  loop.step(0.0, 0.0);
  const double f = loop.step(10.0, 0.0);  // raw Ė_f = 10000 → filtered 5568.63
  EXPECT_NEAR(f, 5568.63, 0.01);
  const double f2 = loop.step(10.0, 0.0);  // raw 0 → 5568.63 (1 − α) = 2467.67
  EXPECT_NEAR(f2, 2467.67, 0.01);
}

TEST(SeaForceLoop, SaturatesAndResets) {
  SeaForceLoop loop(gains(3.0, 0.0, 1.0, 0.0), 1e-3, 800.0);
  EXPECT_DOUBLE_EQ(loop.step(1000.0, 0.0), 800.0);
  EXPECT_TRUE(loop.saturated());
  EXPECT_DOUBLE_EQ(loop.step(-1000.0, 0.0), -800.0);
  EXPECT_TRUE(loop.saturated());
  EXPECT_NEAR(loop.step(10.0, 10.0), 10.0, 1e-12);
  EXPECT_FALSE(loop.saturated());
  loop.reset();
  EXPECT_DOUBLE_EQ(loop.errorRate(), 0.0);
  EXPECT_DOUBLE_EQ(loop.error(), 0.0);
}

}  // namespace
}  // namespace domo::actuation
