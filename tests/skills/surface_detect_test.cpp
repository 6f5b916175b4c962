// ShelfDetect (thesis §7.4, Appendix A 25) on rendered images of the simulated Domo: the two green
// fiducials by HSV thresholding, their pixel centres and the shelf edge in {W}, against the
// simulator's ground truth (SimRobot::fiducialPositions()); and the edge geometry from two rays.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "domo/skills/shelf_detect.hpp"
#include "domo/slate/process.hpp"
#include "domo/vision/pinhole_camera.hpp"
#include "surface_test_util.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

Vec3 truthMid(const sim::SimRobot& r) {
  const auto f = r.fiducialPositions();
  return 0.5 * (f[0] + f[1]);
}

/// The truth fiducials projected by the eye's true camera (the rendered pose and focal length, not
/// the frame's reported ones), sorted by column like the detector's output.
std::array<Vec2, 2> truthPixels(const sim::SimRobot& r, robot::Eye eye, const std::array<Vec3, 2>& f) {
  const vision::PinholeCamera cam(r.trueEyeIntrinsics(eye));
  const Iso3 T_W_C = r.cameraPose(eye);
  std::array<Vec2, 2> px{*cam.project(T_W_C, f[0]), *cam.project(T_W_C, f[1])};
  if (px[0].x() > px[1].x()) std::swap(px[0], px[1]);
  return px;
}

std::array<Vec3, 2> sortedLike(const std::array<Vec2, 2>& px_truth, const sim::SimRobot& r, robot::Eye eye,
                               std::array<Vec3, 2> f) {
  const vision::PinholeCamera cam(r.trueEyeIntrinsics(eye));
  if ((*cam.project(r.cameraPose(eye), f[0]) - px_truth[0]).norm() > 1e-6) std::swap(f[0], f[1]);
  return f;
}

}  // namespace

TEST(ShelfEdge, LevelRaysGiveTheStickersAtTheirSpacing) {
  // Hand-computed: camera at the origin, stickers at (0.5, ∓0.15, −0.3): level, 0.3 m apart.
  const Vec3 o = Vec3::Zero();
  const Vec3 a(0.5, -0.15, -0.3), b(0.5, 0.15, -0.3);
  ShelfDetectorParams p;
  std::array<Vec3, 2> x;
  ASSERT_EQ(shelfEdgeFromRays(o, {a.normalized(), b.normalized()}, p, x), Status::ok);
  EXPECT_LT((x[0] - a).norm(), 1e-12);
  EXPECT_LT((x[1] - b).norm(), 1e-12);
  // A different height and asymmetric placement.
  const Vec3 o2(0.1, 0.2, 0.6), c(0.7, -0.3, 0.25), d(0.55, -0.0403, 0.25);  // ‖c − d‖ = 0.3 (0.15² + 0.2597²)
  p.fiducial_spacing = (c - d).norm();
  ASSERT_EQ(shelfEdgeFromRays(o2, {(c - o2).normalized(), (d - o2).normalized()}, p, x), Status::ok);
  EXPECT_LT((x[0] - c).norm(), 1e-12);
  EXPECT_LT((x[1] - d).norm(), 1e-12);
}

TEST(ShelfEdge, DegenerateAndInvalidRaysAreRejected) {
  ShelfDetectorParams p;
  std::array<Vec3, 2> x;
  const Vec3 r = Vec3(1, 0, -0.5).normalized();
  EXPECT_EQ(shelfEdgeFromRays(Vec3::Zero(), {r, r}, p, x), Status::indeterminate);  // one ray twice
  EXPECT_EQ(shelfEdgeFromRays(Vec3::Zero(), {Vec3(NAN, 0, 0), r}, p, x), Status::invalid_input);
  // Rays 0.01 rad apart at the spacing 0.3 m: 30 m away, beyond max_range.
  const Vec3 r2 = Eigen::AngleAxisd(0.01, Vec3::UnitZ()) * r;
  EXPECT_EQ(shelfEdgeFromRays(Vec3::Zero(), {r, r2}, p, x), Status::indeterminate);
  p.hue_max = 10;
  p.hue_min = 20;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  ShelfDetectorParams q;
  q.fiducial_spacing = -1.0;
  EXPECT_THROW(ShelfDetector{q}, std::invalid_argument);
}

namespace {

struct Worst {
  double px = 0.0, fiducial = 0.0, mid = 0.0;  // px; m; m
};

/// Both sizes, both eyes, with or without the calibration error; the largest errors into `w`.
void findTheTwoFiducials(bool perfect_calibration, Worst& w) {
  const double tol_fiducial = perfect_calibration ? 0.03 : 0.065, tol_mid = perfect_calibration ? 0.025 : 0.065;
  for (const auto& size : {std::pair<int, int>{320, 240}, std::pair<int, int>{160, 120}}) {
    sim::SimRobot robot(test::shelfScenario(), test::shelfSimParams(size.first, size.second, perfect_calibration));
    test::lookAt(robot, truthMid(robot) + Vec3(0, 0, 0.1), 1.5);
    ShelfDetector detector;
    for (robot::Eye eye : {robot::Eye::right, robot::Eye::left}) {
      const robot::CameraFrame frame = robot.renderEye(eye);
      const ShelfPercept s = detector.process(frame);
      ASSERT_EQ(s.status, Status::ok) << size.first << " blobs " << s.blobs;
      EXPECT_EQ(s.blobs, 2);  // nothing else in the scene is sticker green
      const auto px = truthPixels(robot, eye, robot.fiducialPositions());
      const double tol_px = size.first == 320 ? 1.5 : 1.0;
      for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_LT((s.pixel[k] - px[k]).norm(), tol_px)
            << size.first << " sticker " << k << ": " << s.pixel[k].transpose() << " vs " << px[k].transpose();
      }
      const auto f = sortedLike(px, robot, eye, robot.fiducialPositions());
      for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_LT((s.fiducial_W[k] - f[k]).norm(), tol_fiducial)
            << size.first << " sticker " << k << ": " << s.fiducial_W[k].transpose() << " vs " << f[k].transpose();
        w.px = std::max(w.px, (s.pixel[k] - px[k]).norm());
        w.fiducial = std::max(w.fiducial, (s.fiducial_W[k] - f[k]).norm());
      }
      EXPECT_LT((s.edge_mid_W - truthMid(robot)).norm(), tol_mid);
      w.mid = std::max(w.mid, (s.edge_mid_W - truthMid(robot)).norm());
      EXPECT_NEAR(std::abs(s.edge_dir_W.dot(Vec3::UnitY())), 1.0, 0.01);  // the edge runs along y (yaw 0)
    }
  }
}

}  // namespace

TEST(ShelfDetectSim, FindsTheTwoFiducialsInTheRenderedEye) {
  // The stickers' pixels are scored against the true camera (they do not depend on the
  // calibration); the edge in {W} rests on the frame's reported pose, so its error is the
  // calibration's: measured 2 mm with perfect calibration, 52 mm (stickers) and 51 mm (midpoint)
  // with CalibrationError::realistic(), checked to 30 / 25 mm and 65 mm.
  for (const bool perfect : {true, false}) {
    Worst w;
    findTheTwoFiducials(perfect, w);
    const std::string tag = perfect ? "perfect_" : "realistic_";
    RecordProperty(tag + "worst_pixel_error_px_x100", static_cast<int>(std::lround(100 * w.px)));
    RecordProperty(tag + "worst_fiducial_error_mm", static_cast<int>(std::lround(1000 * w.fiducial)));
    RecordProperty(tag + "worst_edge_mid_error_mm", static_cast<int>(std::lround(1000 * w.mid)));
  }
}

TEST(ShelfDetectSim, NoFiducialsGiveNoEstimate) {
  sim::SimRobot robot(test::shelfScenario(), test::shelfSimParams());
  ShelfDetector detector;
  // Looking away from the shelf: only the cluttered wall and the person-free room.
  test::lookAt(robot, Vec3(1.0, 1.2, 0.9), 1.5);
  const ShelfPercept s = detector.process(robot.renderEye(robot::Eye::right));
  EXPECT_EQ(s.status, Status::no_estimate);
  EXPECT_LT(s.blobs, 2);
  // A shelf scenario without the shelf: nothing either.
  sim::Scenario none = test::shelfScenario();
  none.shelf.enabled = false;
  sim::SimRobot empty(none, test::shelfSimParams());
  test::lookAt(empty, Vec3(0.4, -0.2, 0.4), 1.0);
  EXPECT_EQ(detector.process(empty.renderEye(robot::Eye::right)).status, Status::no_estimate);
  // Not an image.
  robot::CameraFrame blank;
  EXPECT_EQ(detector.process(blank).status, Status::invalid_input);
}

TEST(ShelfDetectSim, TheModulePublishesTheEdgeAndForgetsIt) {
  sim::SimRobot robot(test::shelfScenario(), test::shelfSimParams());
  test::lookAt(robot, truthMid(robot) + Vec3(0, 0, 0.1), 1.5);
  SteppedClock clock(robot.timeNs());  // the process's time continues the robot's
  clock.attach(robot);
  slate::Process process(clock);
  LatestValue<ShelfPercept> percepts;
  auto& module = process.add<ShelfDetect>(percepts);
  ShelfDetector detector;
  ShelfPerceptionRunner runner(robot, detector, percepts);
  process.start();
  for (int i = 0; i < 50; ++i) {
    process.runCycles(1);
    runner.poll();
  }
  const ShelfState& s = module.output().value();
  ASSERT_TRUE(s.present());
  // With the realistic calibration error (measured 31 mm; 0 mm with perfect calibration).
  EXPECT_LT((s.edge_mid.value - truthMid(robot)).norm(), 0.04);
  RecordProperty("edge_mid_error_mm",
                 static_cast<int>(std::lround(1000 * (s.edge_mid.value - truthMid(robot)).norm())));
  EXPECT_GT(s.frames, 3);
  // No new percepts: stale after the timeout.
  process.runCycles(60);
  EXPECT_EQ(module.output().value().edge_mid.status, Status::stale);
}
