// Accuracy of the affine visual-motion model (§6.1.1) against the pipeline a user would reach for
// instead (the LK peer of benchmarks/vision_bench.cpp: cv::Canny → at most 2000 edge points →
// pyramidal Lucas-Kanade → RANSAC affine), on the same seeded frames: translations, rotations,
// scales, shears and a combined motion of a textured background, each with a textured disc moving
// on its own, at 160×120 and at 320×240 (motions scaled with the image; at 320×240 rotations and
// scales move the corners by more than the 11×11 window's ±5 px).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "domo/core/random.hpp"
#include "domo/vision/affine_motion.hpp"
#include "domo/vision/synthetic_scene.hpp"

namespace domo::vision {
namespace {

namespace syn = synthetic;

// prev → next: x' = c + s R(angle) Sh(shear) (x − c) + t, about the image centre c.
Mat23 aboutCentre(double angle_deg, double scale, double shear, Vec2 t, cv::Size size) {
  const double a = angle_deg * M_PI / 180.0;
  Mat2 R, Sh;
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  Sh << 1.0, shear, 0.0, 1.0;
  const Mat2 L = scale * R * Sh;
  const Vec2 c(0.5 * (size.width - 1), 0.5 * (size.height - 1));
  Mat23 A;
  A.leftCols<2>() = L;
  A.col(2) = c + t - L * c;
  return A;
}

// The LK peer, as in BM_PeerLkAffine.
Mat23 lkPeer(const cv::Mat& prev, const cv::Mat& next) {
  cv::Mat edges;
  cv::Canny(prev, edges, 50, 150);
  std::vector<cv::Point2f> all, p0, p1, src, dst;
  for (int y = 0; y < edges.rows; ++y) {
    for (int x = 0; x < edges.cols; ++x) {
      if (edges.at<std::uint8_t>(y, x)) all.emplace_back(float(x), float(y));
    }
  }
  const std::size_t stride = std::max<std::size_t>(1, all.size() / 2000);
  for (std::size_t i = 0; i < all.size(); i += stride) p0.push_back(all[i]);
  std::vector<std::uint8_t> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(prev, next, p0, p1, status, err);
  for (std::size_t i = 0; i < p0.size(); ++i) {
    if (status[i]) {
      src.push_back(p0[i]);
      dst.push_back(p1[i]);
    }
  }
  const cv::Mat M = cv::estimateAffine2D(src, dst);
  Mat23 A = identityAffine();
  if (!M.empty()) {
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 3; ++c) A(r, c) = M.at<double>(r, c);
    }
  }
  return A;
}

struct Means {
  double ours = 0.0, lk = 0.0;
};

Means compareAt(cv::Size size) {
  const double k = size.width / 160.0;
  struct Motion {
    const char* name;
    double angle_deg, scale, shear;
    Vec2 t;  // at 160×120; ×k
  };
  const Motion motions[] = {
      {"translation", 0.0, 1.0, 0.0, Vec2(2.3, -1.6)}, {"translation2", 0.0, 1.0, 0.0, Vec2(-3.4, 2.1)},
      {"rotation", 2.0, 1.0, 0.0, Vec2(0.4, 0.3)},     {"rotation-", -1.5, 1.0, 0.0, Vec2(-0.6, 0.5)},
      {"scale", 0.0, 1.03, 0.0, Vec2(-0.5, 0.2)},      {"shrink", 0.0, 0.975, 0.0, Vec2(0.8, 0.6)},
      {"shear", 0.0, 1.0, 0.03, Vec2(0.7, -0.4)},      {"combined", 1.5, 1.01, 0.0, Vec2(1.7, -1.2)},
  };
  AffineMotionModel model;
  Means m;
  std::uint64_t seed = 101;
  int n = 0;
  for (const Motion& mo : motions) {
    const Mat23 A = aboutCentre(mo.angle_deg, mo.scale, mo.shear, mo.t * k, size);
    syn::MovingDisc disc;
    disc.centre = Vec2(108, 52) * k;
    disc.radius = 16 * k;
    disc.motion = identityAffine();  // the object moves by (−3, 2.5)·k px relative to the background
    disc.motion.col(2) = applyAffine(A, disc.centre) - disc.centre + Vec2(-3.0, 2.5) * k;
    const syn::AffinePair pair = syn::makeAffinePair(size, A, {disc}, 1.5, seed++);
    const MotionEstimate& est = model.estimate(pair.prev, pair.next);
    EXPECT_EQ(est.status, Status::ok) << mo.name << " " << size.width << ": " << est.message;
    const double ours = affineEndpointError(est.A, A, size.width, size.height);
    const double lk = affineEndpointError(lkPeer(pair.prev, pair.next), A, size.width, size.height);
    std::printf("[ %3dx%3d %-12s ] EPE ours %.4f px (inliers %d of %d edges) | LK peer %.4f px\n", size.width,
                size.height, mo.name, ours, est.inliers, int(est.edges.size()), lk);
    m.ours += ours;
    m.lk += lk;
    ++n;
  }
  m.ours /= n;
  m.lk /= n;
  std::printf("[ %3dx%3d mean         ] EPE ours %.4f px | LK peer %.4f px\n", size.width, size.height, m.ours, m.lk);
  return m;
}

TEST(MotionAccuracy, AtLeastAsAccurateAsTheLkPeerAt160x120) {
  const Means m = compareAt(cv::Size(160, 120));
  EXPECT_LT(m.ours, 0.2);
  EXPECT_LE(m.ours, m.lk);
}

TEST(MotionAccuracy, AtLeastAsAccurateAsTheLkPeerAt320x240) {
  const Means m = compareAt(cv::Size(320, 240));
  EXPECT_LE(m.ours, m.lk);
}

// An image whose motion is exact: soft-edged discs (an erf profile across each outline) evaluated
// at every pixel centre through the inverse motion, so next is prev moved by A to within the 8-bit
// rounding (makeAffinePair's frames are warped with bilinear sampling on OpenCV's 1/32-px grid).
struct SoftDisc {
  double x, y, r, contrast, softness;
};

cv::Mat renderDiscs(cv::Size size, const std::vector<SoftDisc>& discs, const Mat23& A, double noise, Rng& rng) {
  cv::Mat acc(size, CV_64FC1, cv::Scalar(128.0));
  Mat3 H = Mat3::Identity();
  H.topRows<2>() = A;
  const Mat3 Hinv = H.inverse();
  for (const SoftDisc& d : discs) {
    // The disc's footprint in this image, with a margin for the soft edge.
    const Vec3 c = H * Vec3(d.x, d.y, 1.0);
    const double reach = 1.1 * (d.r + 6.0 * d.softness) + 1.0;
    const int x0 = std::max(0, int(c.x() - reach)), x1 = std::min(size.width - 1, int(c.x() + reach));
    const int y0 = std::max(0, int(c.y() - reach)), y1 = std::min(size.height - 1, int(c.y() + reach));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Vec3 p = Hinv * Vec3(x, y, 1.0);
        const double rho = std::hypot(p.x() - d.x, p.y() - d.y);
        acc.at<double>(y, x) += d.contrast * 0.5 * std::erfc((rho - d.r) / (d.softness * std::sqrt(2.0)));
      }
    }
  }
  cv::Mat out(size, CV_8UC1);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const double grey = acc.at<double>(y, x) + rng.normal(0.0, noise);
      out.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(std::lround(grey));
    }
  }
  return out;
}

// On exactly moved frames the block-matching estimate has no bias of its own: translations with
// fractional parts across the pixel and one beyond the 11×11 window (reached by the refinement).
TEST(MotionAccuracy, UnbiasedOnExactlyMovedFrames) {
  const cv::Size size(320, 240);
  Rng rng(5);
  std::vector<SoftDisc> discs;
  for (int i = 0; i < 960; ++i) {
    SoftDisc d;
    d.x = rng.uniform(-10.0, 330.0);
    d.y = rng.uniform(-10.0, 250.0);
    d.r = std::exp(rng.uniform(std::log(1.5), std::log(40.0)));  // radius, px
    d.contrast = rng.uniform(-60.0, 60.0);                       // grey levels
    d.softness = rng.uniform(0.6, 1.2);                          // σ of the edge profile, px
    discs.push_back(d);
  }
  const cv::Mat prev = renderDiscs(size, discs, identityAffine(), 1.5, rng);
  AffineMotionModel model;
  AffineMotionParams first_only;
  first_only.refine = false;
  AffineMotionModel unrefined(first_only);
  for (const double tx : {0.3, 2.3, 4.6, 6.8}) {
    Mat23 A = identityAffine();
    A(0, 2) = tx;
    A(1, 2) = 0.37 * tx;
    const cv::Mat next = renderDiscs(size, discs, A, 1.5, rng);
    const MotionEstimate& est = model.estimate(prev, next);
    ASSERT_EQ(est.status, Status::ok) << est.message;
    const double epe = affineEndpointError(est.A, A, size.width, size.height);
    const double epe_first = affineEndpointError(unrefined.estimate(prev, next).A, A, size.width, size.height);
    std::printf("[ exact t = (%.2f, %.2f) ] EPE %.4f px (first match only %.4f px), %d edges refined\n", tx, 0.37 * tx,
                epe, epe_first, est.refined);
    EXPECT_LT(epe, 0.012) << tx;
    if (tx > 5.5) {
      EXPECT_GT(epe_first, 2.0 * epe) << "beyond the window only the refinement reaches";
    }
  }
}

}  // namespace
}  // namespace domo::vision
