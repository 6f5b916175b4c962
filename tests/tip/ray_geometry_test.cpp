// Ray-pair closest points (§9.4.1) and the closest point on a tracked ray (§9.2.2).
#include "domo/tip/ray_geometry.hpp"

#include <gtest/gtest.h>

#include "domo/core/se3.hpp"

namespace domo::tip {
namespace {

TEST(RayGeometry, SkewRaysMeetAtTheHandComputedPoints) {
  // Ray 1 along x from the origin, ray 2 along y from (2, −3, 1): closest points (2,0,0) and
  // (2,0,1), α1 = 2, α2 = 3, distance 1, midpoint (2, 0, 0.5).
  const Ray r1{Vec3::Zero(), Vec3::UnitX()};
  const Ray r2{Vec3(2, -3, 1), Vec3::UnitY()};
  const auto c = closestPointsBetweenRays(r1, r2);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->alpha1, 2.0, 1e-12);
  EXPECT_NEAR(c->alpha2, 3.0, 1e-12);
  EXPECT_NEAR(c->distance, 1.0, 1e-12);
  EXPECT_NEAR((c->midpoint - Vec3(2, 0, 0.5)).norm(), 0.0, 1e-12);
}

TEST(RayGeometry, IntersectingRaysHaveZeroDistance) {
  const Vec3 x(0.1, 0.2, 0.3);
  const Ray r1{Vec3(0, 0, -0.5), (x - Vec3(0, 0, -0.5)).normalized()};
  const Ray r2{Vec3(0.4, 0, -0.4), (x - Vec3(0.4, 0, -0.4)).normalized()};
  const auto c = closestPointsBetweenRays(r1, r2);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->distance, 0.0, 1e-12);
  EXPECT_NEAR((c->midpoint - x).norm(), 0.0, 1e-12);
}

TEST(RayGeometry, ParallelRaysAndPointsBehindTheStartAreNotOnTheRays) {
  EXPECT_FALSE(closestPointsBetweenRays({Vec3::Zero(), Vec3::UnitX()}, {Vec3(0, 1, 0), Vec3::UnitX()}));
  // The lines cross at (−1, 0, 0), behind the start of ray 1 (α1 = −1 < 0).
  EXPECT_FALSE(closestPointsBetweenRays({Vec3::Zero(), Vec3::UnitX()}, {Vec3(-1, -1, 0), Vec3::UnitY()}));
}

TEST(RayGeometry, HandRayPassesThroughTheFocalPointAndTheDetection) {
  const vision::PinholeCamera cam;
  const Iso3 T_C_H = makeTransform(rotationFromRpy(0.2, -0.4, 0.9), Vec3(0.05, 0.1, 0.5));
  const Vec3 x_H(0.08, 0.15, -0.02);
  const Vec2 pixel = *cam.project(T_C_H * x_H);
  const Ray r = handRay(cam, pixel, T_C_H);
  EXPECT_NEAR(r.direction.norm(), 1.0, 1e-12);
  EXPECT_NEAR((r.origin - T_C_H.inverse().translation()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((closestPointOnRay(r, x_H) - x_H).norm(), 0.0, 1e-9);
}

TEST(RayGeometry, ClosestPointOnRayIsTheProjectionClampedToTheStart) {
  const Ray r{Vec3(1, 0, 0), Vec3::UnitZ()};
  EXPECT_NEAR((closestPointOnRay(r, Vec3(3, 4, 5)) - Vec3(1, 0, 5)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((closestPointOnRay(r, Vec3(3, 4, -5)) - Vec3(1, 0, 0)).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace domo::tip
