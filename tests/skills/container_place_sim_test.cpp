// ContainerPlace (thesis §10.3.1, Fig. 10-11, Fig. 10-12) on the simulated Domo: a paper cup, put upright
// into the right hand by a fixture, is lowered onto the table by CompliantLower until contact and its
// opening found by OpeningDetector near the fixture's prior. Every decision of ContainerPlace comes from
// the measured joints and the opening's sightings; the simulator's truth only scores.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "support/container_place_rig.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

void trace(const examples::ContainerPlaceRig& t) {
  const Vec3 c = t.trueOpeningW(), o = t.place->opening();
  std::printf("t %.2f %s found %d opening %.3f %.3f %.3f (true %.3f %.3f %.3f) above table %.3f tilt %.3f owner %s\n",
              t.rig.process->now(), std::string(slate::toString(t.place->stage())).c_str(), t.place->openingFound(),
              o.x(), o.y(), o.z(), c.x(), c.y(), c.z(), t.heightAboveTable(), t.containerTilt(), t.armOwner().c_str());
}

examples::ContainerPlaceSetup calibrated() {
  examples::ContainerPlaceSetup s;
  s.perfect_calibration = true;
  return s;
}

struct PlaceRun {
  explicit PlaceRun(const examples::ContainerPlaceSetup& s) : t(s) {
    if (std::getenv("CONTAINER_DEBUG")) {
      t.after_cycle = [this] {
        if (++n % 50 == 0) trace(t);
      };
    }
  }
  examples::ContainerPlaceRig t;
  int n = 0;
};

TEST(ContainerPlaceSim, LowersTheCupOntoTheTableUntilContactAndFindsItsOpening) {
  // Measured: lowered 54 mm until the contact was felt, the cup's bottom 7 mm above the table at one edge
  // (it leans 0.57 rad: the fixture's grasp holds it 0.35 rad off vertical and the lowering does not align
  // it), the opening 18.6 mm from the true rim centre (the prior was 18 mm off: the tilted rim is not on the
  // prior's plane). Not yet "standing on the table" (docs/containers.md).
  PlaceRun r(calibrated());
  examples::ContainerPlaceRig& t = r.t;
  const double start_height = t.heightAboveTable();
  ASSERT_TRUE(t.request());
  const bool finished = t.untilOutcome(20.0);
  trace(t);
  ASSERT_TRUE(finished) << slate::toString(t.place->stage());
  EXPECT_EQ(t.place->outcome(), ContainerPlaceOutcome::placed) << toString(t.place->outcome());
  const double found_error = (t.place->opening() - t.trueOpeningW()).norm();
  std::printf(
      "placed: lowered %.1f mm (the cup's bottom was %.1f mm above the table), now %.1f mm above it, tilt "
      "%.3f rad; opening found %.1f mm from the true rim centre; in {H} %s\n",
      1000 * t.place->descent(), 1000 * start_height, 1000 * t.heightAboveTable(), t.containerTilt(),
      1000 * found_error, t.place->openingH().tip_H.ok() ? "ok" : "missing");
  EXPECT_GT(start_height, 0.05);
  EXPECT_GT(t.place->descent(), 0.04);               // lowered until the table stopped it ...
  EXPECT_LT(std::abs(t.heightAboveTable()), 0.012);  // ... on the table (its lower edge touching)
  EXPECT_LT(found_error, 0.025);
  EXPECT_TRUE(t.place->openingH().tip_H.ok());
  EXPECT_TRUE(t.rig.robot.objectInHand("tool", body::Side::right));  // kept held, as the thesis does
}

TEST(ContainerPlaceParams, RejectBadValues) {
  ContainerPlaceParams p;
  EXPECT_NO_THROW(p.validate());
  p.opening_H = Vec3(std::nan(""), 0.0, 0.0);
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.min_sightings = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_STREQ(toString(ContainerPlaceOutcome::no_surface), "no_surface");
}

}  // namespace
