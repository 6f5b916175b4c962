// The HIC of §4.6.1 against hand-computed values, its inverse, and the Fig. 4-13 configurations.
#include "domo/safety/hic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "domo/core/random.hpp"

namespace domo::safety {
namespace {

TEST(Hic, EffectiveRobotMass) {
  HicParams p;  // Domo, Fig. 4-13 caption
  // Mrob = 2.8 + 120/(120 + 3000) · 12 = 2.8 + 0.461538 = 3.261538 kg
  EXPECT_NEAR(effectiveRobotMass(p), 3.261538, 1e-6);
  // A stiff drive (Ks = ∞): the whole rotor couples, Mrob = Mlink + Mrot.
  p.drive_stiffness = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(effectiveRobotMass(p), 14.8);
  // A very soft drive decouples the rotor: Mrob → Mlink.
  p.drive_stiffness = 1e-6;
  EXPECT_NEAR(effectiveRobotMass(p), 2.8, 1e-9);
  // Ks = γ couples half of it.
  p.drive_stiffness = p.joint_stiffness;
  EXPECT_DOUBLE_EQ(effectiveRobotMass(p), 2.8 + 6.0);
  // An override (the Puma 560) is used as is.
  p.robot_mass_override = 25.0;
  EXPECT_DOUBLE_EQ(effectiveRobotMass(p), 25.0);
}

TEST(Hic, HandComputedForDomo) {
  // 2 (2/π)^{3/2} = 2 · 0.507949 = 1.015898; (25000/4)^{3/4} = 6250^{0.75} = 702.927;
  // product 714.102. Mass term (3.261538/7.261538)^{7/4} = 0.449153^{1.75} = 0.246427.
  // HIC(1 m/s) = 714.102 · 0.246427 = 175.974.
  const HicParams p;
  EXPECT_NEAR(hicScale(p.covering_stiffness, p.operator_mass), 714.102, 1e-3);
  EXPECT_NEAR(headInjuryCriterion(p, 1.0), 175.974, 1e-3);
  // v = (100 / 175.974)^{2/5} = 0.79766 m/s
  EXPECT_NEAR(speedForHic(p, 100.0), 0.79766, 1e-5);
  // The v^{5/2} law: doubling the speed multiplies the HIC by 2^{2.5} = 5.65685.
  EXPECT_NEAR(headInjuryCriterion(p, 2.0) / headInjuryCriterion(p, 1.0), 5.656854, 1e-6);
}

TEST(Hic, HandComputedPuma) {
  // (25/29)^{1.75} = 0.862069^{1.75} = 0.771256 → 714.102 · 0.771256 = 550.755
  HicParams p;
  p.robot_mass_override = 25.0;
  EXPECT_NEAR(headInjuryCriterion(p, 1.0), 550.755, 1e-3);
}

TEST(Hic, InverseRoundTrip) {
  Rng rng(4613);
  for (int i = 0; i < 200; ++i) {
    const double m = rng.uniform(0.5, 40.0), kcov = rng.uniform(1e3, 1e5), moper = rng.uniform(2.0, 6.0);
    const double v = rng.uniform(0.05, 3.0);
    const double h = headInjuryCriterion(m, kcov, moper, v);
    EXPECT_NEAR(speedForHic(m, kcov, moper, h), v, 1e-12 * v + 1e-13);
    EXPECT_NEAR(headInjuryCriterion(m, kcov, moper, speedForHic(m, kcov, moper, 100.0)), 100.0, 1e-9);
    EXPECT_NEAR(robotMassForHic(kcov, moper, v, h), m, 1e-8 * m);
  }
  EXPECT_THROW(speedForHic(HicParams{}, -1.0), std::invalid_argument);
  EXPECT_DOUBLE_EQ(speedForHic(HicParams{}, 0.0), 0.0);
}

TEST(Hic, RobotMassAndStiffnessThatGiveAFigure) {
  const HicParams p;
  // No finite mass reaches the Mrob → ∞ limit 714.1 at 1 m/s.
  EXPECT_TRUE(std::isnan(robotMassForHic(p.covering_stiffness, p.operator_mass, 1.0, 800.0)));
  // Ks from a mass: the inverse of Mrob(Ks).
  const double m = effectiveRobotMass(p);
  EXPECT_NEAR(driveStiffnessForMass(m, p.link_mass, p.rotor_mass, p.joint_stiffness), 120.0e3, 1e-6);
  // Below Mlink no stiffness can give the mass.
  EXPECT_TRUE(std::isnan(driveStiffnessForMass(2.0, p.link_mass, p.rotor_mass, p.joint_stiffness)));
}

// Negative or non-finite masses and stiffnesses used to give finite HIC figures (a negative link
// mass, a NaN override silently ignored); every entry point now throws naming the argument.
TEST(Hic, RejectsNegativeAndNonFiniteInputs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto throwsNaming = [](auto f, const std::string& name) {
    try {
      f();
      ADD_FAILURE() << name << ": no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  const auto withField = [](double HicParams::*field, double v) {
    HicParams p;
    p.*field = v;
    return p;
  };
  throwsNaming([&] { effectiveRobotMass(withField(&HicParams::link_mass, -2.8)); }, "link_mass");
  throwsNaming([&] { effectiveRobotMass(withField(&HicParams::rotor_mass, -12.0)); }, "rotor_mass");
  throwsNaming([&] { effectiveRobotMass(withField(&HicParams::drive_stiffness, -1.0)); }, "drive_stiffness");
  throwsNaming([&] { effectiveRobotMass(withField(&HicParams::joint_stiffness, 0.0)); }, "joint_stiffness");
  throwsNaming([&] { effectiveRobotMass(withField(&HicParams::robot_mass_override, nan)); }, "robot_mass_override");
  throwsNaming([&] { effectiveRobotMass(withField(&HicParams::robot_mass_override, -25.0)); }, "robot_mass_override");
  throwsNaming([&] { headInjuryCriterion(withField(&HicParams::covering_stiffness, -25e3), 1.0); },
               "covering_stiffness");
  throwsNaming([&] { headInjuryCriterion(withField(&HicParams::operator_mass, nan), 1.0); }, "operator_mass");
  throwsNaming([&] { headInjuryCriterion(-3.0, 25e3, 4.0, 1.0); }, "robot_mass");
  throwsNaming([&] { headInjuryCriterion(3.0, 25e3, 4.0, -1.0); }, "speed");
  throwsNaming([&] { headInjuryCriterion(3.0, 25e3, 4.0, inf); }, "speed");
  throwsNaming([&] { speedForHic(3.0, 25e3, -4.0, 100.0); }, "operator_mass");
  throwsNaming([&] { robotMassForHic(25e3, 4.0, 0.0, 100.0); }, "speed");
  throwsNaming([&] { driveStiffnessForMass(3.0, 2.8, -12.0, 3e6); }, "rotor_mass");
  throwsNaming([&] { rotorCoupling(nan, 3e6); }, "drive_stiffness");
  // The documented no-solution cases still return NaN for valid inputs, and Ks = +inf stays valid.
  EXPECT_TRUE(std::isnan(robotMassForHic(25e3, 4.0, 1.0, 0.0)));
  EXPECT_DOUBLE_EQ(effectiveRobotMass(withField(&HicParams::drive_stiffness, inf)), 14.8);
}

TEST(Hic, Fig413Configurations) {
  const auto configs = fig413Configurations();
  ASSERT_EQ(configs.size(), 5u);
  EXPECT_EQ(configs[0].name, "Domo");
  EXPECT_EQ(configs[4].name, "Puma 560");
  // Our values from the caption's parameters (hand-computed with the formula above):
  const double expected[5] = {175.974, 257.722, 469.831, 489.420, 550.755};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(headInjuryCriterion(configs[i].params, 1.0), expected[i], 1e-3) << configs[i].name;
  }
  // The SEA and cable drive lower the HIC monotonically down the table.
  for (std::size_t i = 1; i < 5; ++i) {
    EXPECT_LT(headInjuryCriterion(configs[i - 1].params, 1.0), headInjuryCriterion(configs[i].params, 1.0));
  }
  // The thesis's numbers are carried for the report, unchanged.
  EXPECT_DOUBLE_EQ(configs[0].thesis_hic_at_1ms, 167.0);
  EXPECT_DOUBLE_EQ(configs[0].thesis_vmax_hic100, 0.84);
  EXPECT_DOUBLE_EQ(configs[4].thesis_hic_at_1ms, 550.0);
}

}  // namespace
}  // namespace domo::safety
