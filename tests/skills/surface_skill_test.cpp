// The placement rule of SurfacePlace (thesis §7.5): η = g_a/‖a‖ and the lay-down rule against
// hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "domo/skills/surface_place.hpp"

using namespace domo;
using namespace domo::skills;

TEST(Placement, StabilityIsApertureOverAxisLength) {
  // η = g_a / ‖a‖ (§7.5): 60 mm over a = (0.03, 0.04, 0.12) (‖a‖ = 0.13) → 0.4615: upright.
  PlacementDecision d = choosePlacement(0.06, Vec3(0.03, 0.04, 0.12));
  ASSERT_TRUE(d.ok());
  EXPECT_NEAR(d.stability, 0.06 / 0.13, 1e-12);
  EXPECT_EQ(d.placement, Placement::upright);
  // A spoon: g_a 25 mm → lying down whatever η (g_a < 30 mm).
  EXPECT_EQ(choosePlacement(0.025, Vec3(0, 0, 0.05)).placement, Placement::lying_down);
  // A roller: g_a 40 mm, ‖a‖ = 0.2 → η = 0.2 < 0.25: lying down.
  d = choosePlacement(0.04, Vec3(0, 0.12, 0.16));
  EXPECT_NEAR(d.stability, 0.2, 1e-12);
  EXPECT_EQ(d.placement, Placement::lying_down);
  // Just above both thresholds: η = 0.26, g_a = 31 mm → upright.
  EXPECT_EQ(choosePlacement(0.031, Vec3(0.031 / 0.26, 0, 0)).placement, Placement::upright);
  // Bad input: a clear status, no decision.
  EXPECT_EQ(choosePlacement(NAN, Vec3(0, 0, 0.1)).status, Status::invalid_input);
  EXPECT_EQ(choosePlacement(0.05, Vec3::Zero()).status, Status::invalid_input);
  EXPECT_EQ(choosePlacement(-0.01, Vec3(0, 0, 0.1)).status, Status::invalid_input);
}
