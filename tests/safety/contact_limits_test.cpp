// ISO/TS 15066 transient-contact limits (include/domo/safety/contact_limits.hpp) against values
// computed by hand from Annex A's tables for Domo's effective mass (HicParams defaults, §4.6.1).
#include "domo/safety/contact_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace domo::safety {
namespace {

// Mrob = 2.8 + 120/(120 + 3000) · 12 = 3.261538 kg.
constexpr double kDomoMass = 2.8 + 120.0 / 3120.0 * 12.0;

TEST(ContactLimits, DomoMassIsTheHicEffectiveMass) { EXPECT_NEAR(effectiveRobotMass(HicParams{}), kDomoMass, 1e-12); }

TEST(ContactLimits, ReducedMassByHand) {
  // (1/0.6 + 1/3.261538)^-1 = 0.506773 kg
  EXPECT_NEAR(reducedMass(0.6, kDomoMass), 0.5067729, 1e-6);
  // a robot much heavier than the region: μ → m_H
  EXPECT_NEAR(reducedMass(40.0, 1e9), 40.0, 1e-5);
}

TEST(ContactLimits, HandAndChestSpeedLimitsByHand) {
  const BodyRegion& hand = bodyRegion("hands and fingers");
  const BodyRegion& chest = bodyRegion("chest");
  EXPECT_DOUBLE_EQ(hand.transientForce(), 280.0);
  EXPECT_DOUBLE_EQ(chest.transientForce(), 280.0);
  // 280 / √(0.506773 · 75000) = 1.43622 m/s
  EXPECT_NEAR(transientSpeedLimit(hand, kDomoMass), 1.436219, 1e-5);
  // μ = (1/40 + 1/3.261538)^-1 = 3.015647 kg; 280 / √(3.015647 · 25000) = 1.01976 m/s
  EXPECT_NEAR(transientSpeedLimit(chest, kDomoMass), 1.019759, 1e-5);
  // With the 25 kN/m covering in series: the hand's k = 18.75 kN/m, twice the speed (k quartered).
  EXPECT_NEAR(transientSpeedLimit(hand, kDomoMass, 25.0e3), 2.872438, 1e-5);
  EXPECT_NEAR(transientSpeedLimit(chest, kDomoMass, 25.0e3), 1.442158, 1e-5);
}

TEST(ContactLimits, ForceAtTheHicSpeedLimit) {
  // At 0.798 m/s (HIC 100, docs/experiments/hic.md): F = 0.798 · √(μ k).
  EXPECT_NEAR(transientContactForce(bodyRegion("hands and fingers"), kDomoMass, 0.798), 155.575, 1e-2);
  EXPECT_NEAR(transientContactForce(bodyRegion("chest"), kDomoMass, 0.798), 219.110, 1e-2);
}

TEST(ContactLimits, EnergyAtTheSpeedLimitEqualsTheEnergyLimit) {
  // ½ μ v_max² = F_T² / (2k) for every region where transient contact is allowed (Annex A.3).
  for (const BodyRegion& r : kBodyRegions) {
    if (!r.transient_allowed) continue;
    const double v = transientSpeedLimit(r, kDomoMass);
    EXPECT_NEAR(transferredEnergy(r, kDomoMass, v), transientEnergyLimit(r), 1e-9 * transientEnergyLimit(r)) << r.name;
  }
  // chest: 280² / (2 · 25000) = 1.568 J
  EXPECT_NEAR(transientEnergyLimit(bodyRegion("chest")), 1.568, 1e-12);
}

TEST(ContactLimits, TheHeadAdmitsNoTransientContact) {
  EXPECT_TRUE(std::isnan(transientSpeedLimit(bodyRegion("face"), kDomoMass)));
  EXPECT_TRUE(std::isnan(transientSpeedLimit(bodyRegion("skull and forehead"), kDomoMass)));
  EXPECT_TRUE(std::isnan(transientEnergyLimit(bodyRegion("face"))));
}

TEST(ContactLimits, BadInputThrows) {
  EXPECT_THROW(bodyRegion("elbow"), std::invalid_argument);
  EXPECT_THROW(reducedMass(0.6, -1.0), std::invalid_argument);
  EXPECT_THROW(reducedMass(std::numeric_limits<double>::quiet_NaN(), 3.0), std::invalid_argument);
  EXPECT_THROW(transientContactForce(bodyRegion("chest"), kDomoMass, -0.1), std::invalid_argument);
  EXPECT_THROW(transientSpeedLimit(bodyRegion("chest"), kDomoMass, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace domo::safety
