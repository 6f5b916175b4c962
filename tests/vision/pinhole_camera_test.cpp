#include "domo/vision/pinhole_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "domo/core/random.hpp"

namespace domo::vision {
namespace {

TEST(PinholeCamera, ProjectsAsSection411) {
  CameraIntrinsics k;
  k.f = 200.0;
  k.uc = 150.0;
  k.vc = 100.0;
  const PinholeCamera cam(k);
  // k = [f x / z, f y / z], k' = k + [u_c, v_c].
  const auto p = cam.project(Vec3(0.1, -0.05, 2.0));
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x(), 150.0 + 200.0 * 0.05, 1e-12);
  EXPECT_NEAR(p->y(), 100.0 - 200.0 * 0.025, 1e-12);
  EXPECT_TRUE(cam.projectCentred(Vec3(0.1, -0.05, 2.0))->isApprox(Vec2(10.0, -5.0), 1e-12));
  EXPECT_FALSE(cam.project(Vec3(0.1, 0.0, -1.0)).has_value());  // behind the camera
  EXPECT_FALSE(cam.project(Vec3(NAN, 0.0, 1.0)).has_value());
  // Through a camera pose: a point 1 m in front of a camera at (1, 2, 3) looking along +x_W.
  Iso3 T_W_C = Iso3::Identity();
  T_W_C.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // z_C = x_W, x_C = −y_W, y_C = −z_W
  T_W_C.translation() = Vec3(1, 2, 3);
  EXPECT_TRUE(cam.project(T_W_C, Vec3(2, 2, 3))->isApprox(Vec2(150, 100), 1e-12));
  EXPECT_NEAR(cam.project(T_W_C, Vec3(2, 1.9, 3))->x(), 150 + 20, 1e-9);  // to the right: +u
}

TEST(PinholeCamera, RaysAndBackprojectionInvertProjection) {
  const PinholeCamera cam;
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    const Vec2 px(rng.uniform(0, 320), rng.uniform(0, 240));
    const double z = rng.uniform(0.2, 5.0);
    EXPECT_TRUE(cam.project(cam.backproject(px, z))->isApprox(px, 1e-12));
    EXPECT_NEAR(cam.ray(px).norm(), 1.0, 1e-12);
    EXPECT_TRUE(cam.project(cam.ray(px) * z)->isApprox(px, 1e-12));
  }
}

TEST(PinholeCamera, JacobianMatchesFiniteDifferences) {
  const PinholeCamera cam;
  const Vec3 p(0.12, -0.3, 1.7);
  const Mat23 J = cam.projectionJacobian(p);
  for (int c = 0; c < 3; ++c) {
    Vec3 d = Vec3::Zero();
    d[c] = 1e-6;
    const Vec2 num = (*cam.project(p + d) - *cam.project(p - d)) / 2e-6;
    EXPECT_NEAR(J(0, c), num.x(), 1e-4);
    EXPECT_NEAR(J(1, c), num.y(), 1e-4);
  }
}

TEST(CameraIntrinsics, FovScalingAndValidation) {
  const CameraIntrinsics c = CameraIntrinsics::fromFovY(2 * std::atan(120.0 / 277.1), 320, 240);
  EXPECT_NEAR(c.f, 277.1, 1e-9);
  EXPECT_EQ(c.uc, 159.5);
  EXPECT_EQ(c.vc, 119.5);
  const CameraIntrinsics s = CameraIntrinsics{}.scaled(0.5);  // 320×240 → 160×120
  EXPECT_EQ(s.width, 160);
  EXPECT_EQ(s.height, 120);
  EXPECT_NEAR(s.f, 277.1 / 2, 1e-12);
  EXPECT_NEAR(s.uc, 79.5, 1e-12);  // pixel centres: (159.5 + 0.5) / 2 − 0.5
  EXPECT_NEAR(s.vc, 59.5, 1e-12);
  const PinholeCamera cam;
  EXPECT_TRUE(cam.inImage(Vec2(0, 0)));
  EXPECT_TRUE(cam.inImage(Vec2(319.4, 239.4)));
  EXPECT_FALSE(cam.inImage(Vec2(319.6, 10)));
  EXPECT_FALSE(cam.inImage(Vec2(5, 5), 10.0));
  CameraIntrinsics bad;
  bad.f = 0;
  EXPECT_THROW(PinholeCamera{bad}, std::invalid_argument);
  bad = CameraIntrinsics{};
  bad.width = 0;
  EXPECT_THROW(PinholeCamera{bad}, std::invalid_argument);
  bad = CameraIntrinsics{};
  bad.uc = NAN;
  EXPECT_THROW(PinholeCamera{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace domo::vision
