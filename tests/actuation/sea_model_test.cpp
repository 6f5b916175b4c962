// SEA model: Hooke's law, joint-space mapping and the output impedance of Eq. 4.1 (thesis §4.2).
#include "domo/actuation/sea_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

namespace domo::actuation {
namespace {

using cd = std::complex<double>;

SeaParams armSea() {
  SeaParams p;  // the defaults are the arm SEA of §4.2.1
  return p;
}

ForceGains pd(double kfp, double kfd) {
  ForceGains g;
  g.kfp = kfp;
  g.kfd = kfd;
  g.derivative_cutoff_hz = 0.0;
  return g;
}

TEST(SeaModel, DefaultsAreTheArmSeaOfTheThesis) {
  const SeaModel m;
  EXPECT_DOUBLE_EQ(m.params().spring_stiffness, 91.0e3);  // §4.2.1
  EXPECT_DOUBLE_EQ(m.params().max_force, 800.0);          // §4.2.1
  // N = 2π / 1.5 mm and N² I = 12 kg (the Mrotor of Fig. 4-13).
  EXPECT_NEAR(m.params().gear_ratio, 4188.79, 0.01);
  EXPECT_NEAR(m.reflectedMass(), 12.0, 0.01);
}

TEST(SeaModel, HookesLawAndJointMapping) {
  SeaParams p = armSea();
  p.lever_arm = 0.03;
  const SeaModel m(p);
  // 2 mm of deflection of a 91 kN/m spring is 182 N; on a 30 mm hub that is 5.46 N m.
  EXPECT_NEAR(m.springForce(0.012, 0.010), 182.0, 1e-9);
  EXPECT_NEAR(m.springForce(0.010, 0.012), -182.0, 1e-9);
  EXPECT_NEAR(m.forceToTorque(182.0), 5.46, 1e-12);
  EXPECT_NEAR(m.torqueToForce(5.46), 182.0, 1e-9);
  // Joint stiffness Ks r² = 91000 * 0.0009 = 81.9 N m/rad.
  EXPECT_NEAR(m.jointStiffness(), 81.9, 1e-9);
  // The same 2 mm at the spring is 2/30 rad at the joint: τ = k_θ Δθ.
  EXPECT_NEAR(m.jointStiffness() * (0.002 / 0.03), 5.46, 1e-9);
  EXPECT_NEAR(m.reflectedJointInertia(), m.reflectedMass() * 0.0009, 1e-12);
  EXPECT_NEAR(m.maxJointTorque(), 24.0, 1e-12);
  EXPECT_NEAR(m.motorShaftTorque(800.0), 800.0 / p.gear_ratio, 1e-15);
}

TEST(SeaModel, ImpedanceHandComputedAtFiveHertz) {
  // Ks = 91 kN/m, N² I = 12 kg, Kfp = 3, Kfd = 0.032 s, no filter, b = 0, s = j 2π 5:
  //   s² N² I = −(31.4159)² · 12 = −11843.53 N/m
  //   Ks (1 + Kfp + Kfd s) = 364000 + j 91483.18
  //   Z = (−11843.53 · 91000) / (352156.47 + j 91483.18) = −2866.98 + j 744.78 N/m
  SeaParams p = armSea();
  p.motor_inertia = 12.0 / (p.gear_ratio * p.gear_ratio);
  const SeaModel m(p);
  const cd z = m.outputImpedanceAt(pd(3.0, 0.032), 5.0);
  EXPECT_NEAR(z.real(), -2866.98, 0.01);
  EXPECT_NEAR(z.imag(), 744.78, 0.01);
  // The same through the complex-s overload.
  const cd z2 = m.outputImpedance(pd(3.0, 0.032), cd(0.0, 2.0 * M_PI * 5.0));
  EXPECT_NEAR(std::abs(z - z2), 0.0, 1e-9);
}

TEST(SeaModel, ImpedanceTendsToKsAboveTheClosedLoopBandwidth) {
  // §4.2.2: for s large, F_load / X_load = Ks. With the default (filtered) gains.
  const SeaModel m;
  const ForceGains g;  // defaults: Kfp 3, Kfd 0.032 s, 200 Hz derivative filter
  const double ks = m.params().spring_stiffness;
  double previous_error = 1e300;
  for (double f : {1e2, 1e3, 1e4, 1e5}) {
    const double err = std::abs(m.outputImpedanceAt(g, f) - cd(ks, 0.0)) / ks;
    EXPECT_LT(err, previous_error) << f;  // converges monotonically
    previous_error = err;
  }
  EXPECT_LT(previous_error, 1e-5);
  EXPECT_NEAR(std::abs(m.outputImpedanceAt(g, 1e4)) / ks, 1.0, 1e-3);
  // And at low frequency the force loop makes the actuator much softer than its spring.
  EXPECT_LT(std::abs(m.outputImpedanceAt(g, 1.0)), 0.01 * ks);
}

TEST(SeaModel, StiffActuatorImpedanceIsReflectedRotorInertia) {
  // §4.2.2: for Ks → ∞ the impedance becomes s² N² I (with no control action, D = 0), i.e. it
  // grows with the square of the gear reduction; with a controller it is s² N² I / (1 + N D(s)).
  SeaParams p = armSea();
  p.spring_stiffness = 1e16;
  const SeaModel stiff(p);
  for (double f : {0.5, 5.0, 50.0}) {
    const cd s(0.0, 2.0 * M_PI * f);
    const cd expected = s * s * (p.gear_ratio * p.gear_ratio * p.motor_inertia);
    const cd z = stiff.outputImpedance(pd(0.0, 0.0), s);
    EXPECT_NEAR(std::abs(z - expected) / std::abs(expected), 0.0, 1e-9) << f;
    const ForceGains g = pd(3.0, 0.032);
    const cd zc = stiff.outputImpedance(g, s);
    const cd expected_c = expected / (1.0 + g.kfp + g.kfd * s);
    EXPECT_NEAR(std::abs(zc - expected_c) / std::abs(expected_c), 0.0, 1e-6) << f;
  }
  // Doubling the gear ratio quadruples it.
  SeaParams p2 = p;
  p2.gear_ratio *= 2.0;
  const cd s(0.0, 2.0 * M_PI * 5.0);
  EXPECT_NEAR(std::abs(SeaModel(p2).outputImpedance(pd(0, 0), s)) / std::abs(stiff.outputImpedance(pd(0, 0), s)), 4.0,
              1e-9);
}

TEST(SeaModel, LoopGainWithDerivativeFilter) {
  ForceGains g = pd(2.0, 0.01);
  g.derivative_cutoff_hz = 100.0;
  const double wc = 2.0 * M_PI * 100.0;
  const cd s(0.0, wc);  // at the cutoff the derivative term is Kfd s wc / (s + wc) = Kfd j wc / (1 + j)
  const cd expected = 2.0 + 0.01 * cd(0.0, wc) / cd(1.0, 1.0);
  EXPECT_NEAR(std::abs(SeaModel::loopGain(g, s) - expected), 0.0, 1e-12);
  // Unfiltered: exactly Kfp + Kfd s.
  EXPECT_NEAR(std::abs(SeaModel::loopGain(pd(2.0, 0.01), s) - (2.0 + 0.01 * s)), 0.0, 1e-12);
}

TEST(SeaModel, MotorDampingEntersAsViscousTermAtTheMotor) {
  SeaParams p = armSea();
  p.motor_damping = 1e-5;  // N m s/rad at the shaft → N² b ≈ 175 N s/m at the spring
  const SeaModel m(p);
  EXPECT_NEAR(m.reflectedDamping(), p.gear_ratio * p.gear_ratio * 1e-5, 1e-9);
  const cd s(0.0, 2.0 * M_PI * 3.0);
  const double ks = p.spring_stiffness;
  const cd motor = s * s * m.reflectedMass() + s * m.reflectedDamping();
  const cd expected = motor * ks / (motor + ks * (1.0 + 3.0 + 0.032 * s));
  EXPECT_NEAR(std::abs(m.outputImpedance(pd(3.0, 0.032), s) - expected), 0.0, 1e-9);
}

}  // namespace
}  // namespace domo::actuation
