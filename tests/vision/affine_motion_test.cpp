#include "domo/vision/affine_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.hpp"
#include "domo/vision/synthetic_scene.hpp"
#include "support/hand_scene.hpp"
#include "vision_test_util.hpp"

namespace domo::vision {
namespace {

namespace syn = synthetic;

Mat23 aboutCentre(double angle, double scale, double shear, Vec2 t, cv::Size size) {
  // prev → next: x' = c + S R (x − c) + t, with a shear along u.
  Mat2 R;
  R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  Mat2 Sh;
  Sh << 1.0, shear, 0.0, 1.0;
  const Mat2 L = scale * R * Sh;
  const Vec2 c(0.5 * (size.width - 1), 0.5 * (size.height - 1));
  Mat23 A;
  A.leftCols<2>() = L;
  A.col(2) = c + t - L * c;
  return A;
}

Mat23 translation(double du, double dv) {
  Mat23 A = identityAffine();
  A(0, 2) = du;
  A(1, 2) = dv;
  return A;
}

struct Case {
  const char* name;
  Mat23 A;
};

TEST(AffineMotionModel, RecoversBackgroundAffineAndWeightsForeground) {
  const cv::Size size(160, 120);
  const Case cases[] = {
      {"translation", translation(2.3, -1.6)},
      {"rotation", aboutCentre(2.0 * M_PI / 180, 1.0, 0.0, Vec2(0.4, 0.3), size)},
      {"scale", aboutCentre(0.0, 1.03, 0.0, Vec2(-0.5, 0.2), size)},
      {"shear", aboutCentre(0.0, 1.0, 0.03, Vec2(0.7, -0.4), size)},
  };
  AffineMotionModel model;
  int seed = 11;
  for (const Case& c : cases) {
    syn::MovingDisc disc;
    disc.centre = Vec2(108, 52);
    disc.radius = 16;
    disc.motion = translation(-3.0, 2.5);  // the object moves on its own
    const syn::AffinePair pair = syn::makeAffinePair(size, c.A, {disc}, 1.5, std::uint64_t(seed++));
    const MotionEstimate& est = model.estimate(pair.prev, pair.next);
    ASSERT_EQ(est.status, Status::ok) << c.name << ": " << est.message;
    const double epe = affineEndpointError(est.A, c.A, size.width, size.height);
    // The object's region: prev edges it covers or is about to cover.
    const cv::Mat fg = test::objectRegionInPrev(pair.disc_prev[0], pair.disc_next[0], syn::homography(c.A));
    const auto s = test::scoreSaliency(est, fg, model.params().salient_threshold);
    std::printf(
        "[ %-11s ] edges %zu matched %d inliers %d fits %d | EPE %.3f px | top-%d precision %.2f, "
        "fg recall %.2f, bg false rate %.3f, mean weight fg %.2f bg %.2f px\n",
        c.name, est.edges.size(), est.matched, est.inliers, est.iterations, epe, s.salient, s.precision, s.recall,
        s.false_rate, s.mean_inside, s.mean_outside);
    EXPECT_LT(epe, 0.2) << c.name;
    EXPECT_EQ(s.salient, model.params().top_n) << c.name;
    EXPECT_GE(s.precision, 0.9) << c.name;
    EXPECT_GT(s.mean_inside, 4.0 * s.mean_outside) << c.name;
  }
}

Mat3 yaw(double psi) { return Eigen::AngleAxisd(psi, Vec3::UnitY()).toRotationMatrix(); }

// The claim of Fig. 6-2: during a fast pan (15 px per frame) the windows centred by A_ego keep the
// background estimate right and the tracked person salient; without the prediction the background
// leaves the 11×11 windows and the model fails. A pan is a homography; the affine model is exact
// only for a narrow field of view, so the pan is simulated with a narrow camera (f = 400 px at
// 160×120), where the estimate is compared with the true motion, and with Domo's camera (f ≈ 139 px,
// 60° wide), where no affine map fits better than ~1.8 px on average and the estimate is compared
// with the best affine approximation.
void checkPan(const CameraIntrinsics& cam, const char* name, bool narrow) {
  syn::PanoramaCamera world(cam, 21);
  const double psi = std::atan(15.0 / cam.f);  // 15 px per frame at the image centre
  const Mat3 R1 = yaw(0.0), R2 = yaw(psi);
  // The person the camera tracks barely moves in the image.
  syn::MovingDisc person1, person2;
  person1.centre = Vec2(70, 58);
  person1.radius = person2.radius = 15;
  person2.centre = person1.centre + Vec2(1.5, 0.5);
  std::vector<cv::Mat> m1, m2;
  const cv::Mat prev = world.view(R1, {person1}, 1.5, &m1);
  const cv::Mat next = world.view(R2, {person2}, 1.5, &m2);
  const Mat3 H = world.backgroundMotion(R1, R2);
  const Mat23 best = syn::bestAffine(H, cam.width, cam.height);
  // The kinematic model's camera rotation between the frames: C2_R_C1 = C0_R_C2ᵀ C0_R_C1.
  const Mat23 A_ego = egoMotionPrediction(Iso3(Eigen::Isometry3d(Mat3(R2.transpose() * R1))), cam);
  const cv::Mat person = test::objectRegionInPrev(m1[0], m2[0], H);

  AffineMotionModel model;
  const MotionEstimate without = model.estimate(prev, next);  // copied: the model is reused below
  const double epe_without = test::endpointErrorToHomography(without.A, H, cam.width, cam.height);
  const auto s0 = test::scoreSaliency(without, person, model.params().salient_threshold);
  const MotionEstimate& with = model.estimate(prev, next, MotionPrediction::ego(A_ego));
  ASSERT_EQ(with.status, Status::ok) << with.message;
  const auto s1 = test::scoreSaliency(with, person, model.params().salient_threshold);
  const double best_epe = test::endpointErrorToHomography(best, H, cam.width, cam.height);
  const double with_epe = test::endpointErrorToHomography(with.A, H, cam.width, cam.height);
  const double ego_epe = test::endpointErrorToHomography(A_ego, H, cam.width, cam.height);
  std::printf(
      "[ pan %-6s] without prediction: EPE %.2f px, person precision %.2f | A_ego alone: EPE %.2f px | "
      "with A_ego: EPE %.3f px (best affine %.3f), matched %d, lost %d, person precision %.2f, recall %.2f\n",
      name, epe_without, s0.precision, ego_epe, with_epe, best_epe, with.matched, with.lost, s1.precision, s1.recall);
  EXPECT_TRUE(without.status != Status::ok || epe_without > 10.0) << name;
  EXPECT_LT(s0.precision, 0.5) << name;
  EXPECT_LT(with_epe, best_epe + 0.3) << name;
  EXPECT_GE(s1.precision, 0.9) << name;
  if (narrow) {
    EXPECT_LT(with_epe, 0.3) << name;
    EXPECT_LT(with_epe, ego_epe) << name;  // the measurement refines the kinematic prediction
  }
}

TEST(AffineMotionModel, EgoMotionPredictionKeepsTheEstimateDuringAFastPan) {
  CameraIntrinsics narrow = CameraIntrinsics{}.scaled(0.5);
  narrow.f = 400.0;
  checkPan(narrow, "narrow", true);
  checkPan(CameraIntrinsics{}.scaled(0.5), "Domo", false);
}

// §6.1.2: with A_hand the windows follow the hand and the weights are inverted, so the hand is
// selected over another object moving in the scene.
TEST(AffineMotionModel, HandPredictionSelectsTheHandOverAnotherMovingObject) {
  CameraIntrinsics cam = CameraIntrinsics{}.scaled(0.5);
  const PinholeCamera camera(cam);
  const examples::HandScene scene = examples::handScene();  // the scene of docs/images/vision_hand_prediction.png
  const syn::AffinePair& pair = scene.pair;
  // The kinematic model's hand point, 0.6 m away, moving with the hand in the image.
  const Vec3 p_C1 = camera.backproject(scene.hand.centre, 0.6);
  const Vec3 p_C2 = camera.backproject(scene.hand_next, 0.6);
  const auto A_hand = handMotionPrediction(p_C1, p_C2, cam);
  ASSERT_TRUE(A_hand.has_value());
  const cv::Mat hand_mask = test::objectRegionInPrev(pair.disc_prev[0], pair.disc_next[0], Mat3::Identity());
  const cv::Mat other_mask = test::objectRegionInPrev(pair.disc_prev[1], pair.disc_next[1], Mat3::Identity());

  AffineMotionModel model;
  const MotionEstimate plain = model.estimate(pair.prev, pair.next);
  const auto p_hand = test::scoreSaliency(plain, hand_mask, model.params().salient_threshold);
  const auto p_other = test::scoreSaliency(plain, other_mask, model.params().salient_threshold);
  const MotionEstimate& est = model.estimate(pair.prev, pair.next, MotionPrediction::hand(*A_hand));
  ASSERT_EQ(est.status, Status::ok) << est.message;
  const auto h = test::scoreSaliency(est, hand_mask, model.params().salient_threshold);
  const auto o = test::scoreSaliency(est, other_mask, model.params().salient_threshold);
  std::printf(
      "[ hand      ] no prediction: top-n on hand %.2f, on other %.2f | A_hand: top-n on hand %.2f, on other "
      "%.2f; mean weight hand %.2f, other %.2f (k = %.1f)\n",
      p_hand.precision, p_other.precision, h.precision, o.precision, h.mean_inside, o.mean_inside,
      model.params().hand_k);
  EXPECT_GT(p_other.precision, 0.0);  // without the prediction both objects compete
  EXPECT_GT(p_hand.precision, 0.0);
  EXPECT_GE(h.precision, 0.9);
  EXPECT_EQ(o.precision, 0.0);
  EXPECT_GT(h.mean_inside, 5.0 * o.mean_inside);
  // M_hand = max(0, k − M): no weight exceeds k.
  for (const WeightedEdge& e : est.edges) ASSERT_LE(e.weight, model.params().hand_k + 1e-6);
}

// Step 3: along a straight edge the match is undetermined (the aperture problem), so C_i is long
// along the edge and short across it, and the fit still recovers A from a rectangle's four sides.
TEST(AffineMotionModel, CovarianceFollowsTheApertureProblem) {
  const cv::Size size(120, 90);
  cv::Mat tex(size.height * 2, size.width * 2, CV_8UC1, cv::Scalar(60));
  cv::rectangle(tex, cv::Rect(80, 60, 80, 60), cv::Scalar(190), cv::FILLED);
  cv::GaussianBlur(tex, tex, cv::Size(0, 0), 1.2);
  Mat3 T = Mat3::Identity();
  T(0, 2) = 60;
  T(1, 2) = 45;
  const Mat23 A = translation(0.3, -0.2);
  const cv::Mat prev = syn::render({syn::Layer{tex, cv::Mat(), T}}, size);
  const cv::Mat next = syn::render({syn::Layer{tex, cv::Mat(), T * syn::homography(A).inverse()}}, size);
  AffineMotionModel model;
  const MotionEstimate& est = model.estimate(prev, next);
  ASSERT_EQ(est.status, Status::ok) << est.message;
  EXPECT_LT(affineEndpointError(est.A, A, size.width, size.height), 0.1);
  int vertical = 0, horizontal = 0;
  for (std::size_t i = 0; i < est.edges.size(); ++i) {
    const WeightedEdge& e = est.edges[i];
    const EdgeMotion& m = est.motion[i];
    if (!m.matched) continue;
    const bool on_vertical_side =
        std::abs(e.v - 45.0f) < 20 && (std::abs(e.u - 20.0f) < 3 || std::abs(e.u - 100.0f) < 3);
    const bool on_horizontal_side =
        std::abs(e.u - 60.0f) < 30 && (std::abs(e.v - 15.0f) < 3 || std::abs(e.v - 75.0f) < 3);
    if (on_vertical_side) {
      ++vertical;
      EXPECT_GT(m.cov_vv, 10.0f * m.cov_uu);
      EXPECT_NEAR(m.du, 0.3, 0.1);
    }
    if (on_horizontal_side) {
      ++horizontal;
      EXPECT_GT(m.cov_uu, 10.0f * m.cov_vv);
      EXPECT_NEAR(m.dv, -0.2, 0.1);
    }
  }
  EXPECT_GT(vertical, 40);
  EXPECT_GT(horizontal, 60);
}

TEST(AffineMotionModel, ASingleStraightEdgeIsIndeterminate) {
  const cv::Size size(80, 60);
  cv::Mat tex(size.height * 2, size.width * 2, CV_8UC1, cv::Scalar(60));
  tex.colRange(80, 160).setTo(190);
  cv::GaussianBlur(tex, tex, cv::Size(0, 0), 1.2);
  Mat3 T = Mat3::Identity();
  T(0, 2) = 40;
  T(1, 2) = 30;
  const cv::Mat prev = syn::render({syn::Layer{tex, cv::Mat(), T}}, size);
  const cv::Mat next =
      syn::render({syn::Layer{tex, cv::Mat(), T * syn::homography(translation(0.5, 0)).inverse()}}, size);
  AffineMotionModel model;
  const MotionEstimate& est = model.estimate(prev, next);
  EXPECT_EQ(est.status, Status::indeterminate);
  EXPECT_STRNE(est.message, "");
  EXPECT_TRUE(est.A.isApprox(identityAffine()));
  EXPECT_TRUE(est.salient.empty());
  for (const WeightedEdge& e : est.edges) EXPECT_EQ(e.weight, 0.0f);
}

// The thesis's remark that the Mahalanobis distance is in pixels: a textured object moving 3 px
// relative to the background gets weights of about 3 (less on its straight edges, where only the
// component across the edge counts); the background about 0.
TEST(AffineMotionModel, WeightsAreInPixels) {
  const cv::Size size(160, 120);
  syn::MovingDisc disc;
  disc.centre = Vec2(80, 60);
  disc.radius = 22;
  disc.motion = translation(3.0, 0.0);
  const syn::AffinePair pair = syn::makeAffinePair(size, identityAffine(), {disc}, 1.0, 41);
  AffineMotionModel model;
  const MotionEstimate& est = model.estimate(pair.prev, pair.next);
  ASSERT_EQ(est.status, Status::ok);
  const cv::Mat inner = pair.disc_prev[0].clone();
  cv::erode(inner, inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9)));  // away from the outline
  std::vector<float> fg, bg;
  const cv::Mat outer = test::dilate(pair.disc_prev[0] | pair.disc_next[0], 4);
  for (std::size_t i = 0; i < est.edges.size(); ++i) {
    if (!est.motion[i].matched) continue;
    const WeightedEdge& e = est.edges[i];
    if (inner.at<std::uint8_t>(int(e.v), int(e.u))) fg.push_back(e.weight);
    if (!outer.at<std::uint8_t>(int(e.v), int(e.u))) bg.push_back(e.weight);
  }
  ASSERT_GT(fg.size(), 50u);
  std::nth_element(fg.begin(), fg.begin() + std::ptrdiff_t(fg.size() / 2), fg.end());
  std::nth_element(bg.begin(), bg.begin() + std::ptrdiff_t(bg.size() / 2), bg.end());
  const float fg_median = fg[fg.size() / 2], bg_median = bg[bg.size() / 2];
  std::printf("[ units     ] median weight of the object's inner edges %.2f px (moves 3 px), background %.3f px\n",
              fg_median, bg_median);
  EXPECT_GT(fg_median, 2.0f);
  EXPECT_LT(fg_median, 3.3f);
  EXPECT_LT(bg_median, 0.2f);
}

TEST(AffineMotionModel, BadInputGivesAClearStatus) {
  const syn::AffinePair pair = syn::makeAffinePair(cv::Size(64, 48), translation(1, 0), {}, 1.0, 5);
  AffineMotionModel model;
  auto check = [&](const cv::Mat& a, const cv::Mat& b, const char* what) {
    const MotionEstimate& e = model.estimate(a, b);
    EXPECT_EQ(e.status, Status::invalid_input) << what;
    EXPECT_STRNE(e.message, "") << what;
    EXPECT_TRUE(e.A.isApprox(identityAffine())) << what;
    EXPECT_TRUE(e.salient.empty()) << what;
    EXPECT_TRUE(e.edges.empty()) << what;
  };
  ASSERT_EQ(model.estimate(pair.prev, pair.next).status, Status::ok);  // edges from a good frame first
  check(cv::Mat(), pair.next, "empty prev");
  check(pair.prev, cv::Mat(), "empty next");
  check(pair.prev, pair.next(cv::Rect(0, 0, 60, 48)), "sizes differ");
  cv::Mat f32, u16, bgra;
  pair.prev.convertTo(f32, CV_32F);
  pair.prev.convertTo(u16, CV_16U);
  cv::cvtColor(pair.prev, bgra, cv::COLOR_GRAY2BGRA);
  check(f32, f32, "float frames");
  check(u16, u16, "16-bit frames");
  check(bgra, bgra, "4 channels");
  check(pair.prev, f32, "types differ");
  check(pair.prev(cv::Rect(0, 0, 10, 10)), pair.next(cv::Rect(0, 0, 10, 10)), "too small");
  Mat23 nan = identityAffine();
  nan(0, 2) = NAN;
  const MotionEstimate& e = model.estimate(pair.prev, pair.next, MotionPrediction::ego(nan));
  EXPECT_EQ(e.status, Status::invalid_input);
  // A good frame afterwards works again.
  EXPECT_EQ(model.estimate(pair.prev, pair.next).status, Status::ok);
}

TEST(AffineMotionModel, FrameWithoutEdgesGivesNoEstimate) {
  const cv::Mat flat(120, 160, CV_8UC1, cv::Scalar(100));
  cv::Mat ramp(120, 160, CV_8UC1);
  for (int x = 0; x < 160; ++x) ramp.col(x).setTo(x / 2);  // a gradient too weak for Canny
  AffineMotionModel model;
  for (const cv::Mat& img : {flat, ramp}) {
    const MotionEstimate& e = model.estimate(img, img);
    EXPECT_EQ(e.status, Status::no_estimate);
    EXPECT_STRNE(e.message, "");
    EXPECT_TRUE(e.A.isApprox(identityAffine()));
    EXPECT_TRUE(e.A.allFinite());
    EXPECT_TRUE(e.salient.empty());
    EXPECT_EQ(cv::countNonZero(e.weight_map), 0);
  }
}

TEST(AffineMotionModel, ColourFramesGiveTheSameEstimateAsGrey) {
  const syn::AffinePair pair = syn::makeAffinePair(cv::Size(160, 120), translation(1.3, 0.6), {}, 1.0, 6);
  cv::Mat a, b;
  cv::cvtColor(pair.prev, a, cv::COLOR_GRAY2BGR);
  cv::cvtColor(pair.next, b, cv::COLOR_GRAY2BGR);
  AffineMotionModel grey, colour;
  const MotionEstimate& g = grey.estimate(pair.prev, pair.next);
  const MotionEstimate& c = colour.estimate(a, b);
  ASSERT_EQ(g.status, Status::ok);
  ASSERT_EQ(c.status, Status::ok);
  EXPECT_TRUE(g.A.isApprox(c.A, 1e-12));
  EXPECT_EQ(g.inliers, c.inliers);
}

TEST(AffineMotionModel, IsDeterministicAndDoesNotAllocateAfterWarmUp) {
  const cv::Size size(160, 120);
  const syn::AffinePair p1 = syn::makeAffinePair(size, translation(1.2, -0.7), {}, 1.5, 8);
  syn::MovingDisc disc;
  disc.centre = Vec2(60, 60);
  disc.radius = 15;
  disc.motion = translation(3, 3);
  const syn::AffinePair p2 = syn::makeAffinePair(size, translation(-0.4, 0.9), {disc}, 1.5, 9);
  AffineMotionModel model;
  const Mat23 first = model.estimate(p1.prev, p1.next).A;
  model.estimate(p2.prev, p2.next, MotionPrediction::ego(translation(-0.5, 1.0)));
  model.estimate(p2.prev, p2.next, MotionPrediction::hand(translation(3, 3)));
  {
    domo::test::AllocationCounter count;
    model.estimate(p1.prev, p1.next);
    model.estimate(p2.prev, p2.next);
    model.estimate(p2.prev, p2.next, MotionPrediction::ego(translation(-0.5, 1.0)));
    model.estimate(p2.prev, p2.next, MotionPrediction::hand(translation(3, 3)));
    model.estimate(cv::Mat(), p2.next);
    EXPECT_EQ(count.allocations(), 0u);
  }
  EXPECT_TRUE(model.estimate(p1.prev, p1.next).A == first);
}

TEST(AffineMotionParams, ValidateNamesTheBadField) {
  AffineMotionParams p;
  p.block_size = 4;
  EXPECT_THROW(AffineMotionModel{p}, std::invalid_argument);
  p = AffineMotionParams{};
  p.search_window = 10;
  try {
    AffineMotionModel m(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("search_window"), std::string::npos);
  }
  p = AffineMotionParams{};
  p.outlier_final_px = 5.0;  // above the start
  EXPECT_THROW(AffineMotionModel{p}, std::invalid_argument);
  p = AffineMotionParams{};
  p.refine_margin = -1.0;
  try {
    AffineMotionModel m(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("refine_margin"), std::string::npos);
  }
}

}  // namespace
}  // namespace domo::vision
