// Visual attention (thesis ch. 6): the affine visual-motion model (§6.1.1), InterestRegions (§6.2)
// and both together, against the OpenCV pipelines a user would reach for, on the same synthetic
// frames at 160×120 and 320×240. Counters report the accuracy next to the time: epe_px is the mean
// endpoint error of the estimated background affine against the truth over the image; recall and
// small_recall are the fractions of drawn circles (all, r ≤ 10 px at 160×120) found. OpenCV is
// limited to one thread.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "domo/vision/affine_motion.hpp"
#include "domo/vision/interest_regions.hpp"
#include "domo/vision/synthetic_scene.hpp"

namespace {

using namespace domo;
using namespace domo::vision;

// A textured background under a small rotation, scale and translation, with a textured disc moving
// on its own (the frames of the motion benchmarks).
struct MotionFrames {
  synthetic::AffinePair pair;
  explicit MotionFrames(cv::Size size) {
    const double k = size.width / 160.0;
    const Vec2 c(0.5 * (size.width - 1), 0.5 * (size.height - 1));
    const double a = 1.5 * M_PI / 180, s = 1.01;
    Mat23 A;
    A.leftCols<2>() << s * std::cos(a), -s * std::sin(a), s * std::sin(a), s * std::cos(a);
    A.col(2) = c + Vec2(1.7, -1.2) * k - A.leftCols<2>() * c;
    synthetic::MovingDisc disc;
    disc.centre = Vec2(108, 52) * k;
    disc.radius = 16 * k;
    disc.motion = identityAffine();
    disc.motion.col(2) = Vec2(-2.5, 2.0) * k;
    pair = synthetic::makeAffinePair(size, A, {disc}, 1.5, 7);
  }
  double epe(const Mat23& A) const { return affineEndpointError(A, pair.background, pair.prev.cols, pair.prev.rows); }
};

const MotionFrames& motionFrames(int width) {
  static const MotionFrames small(cv::Size(160, 120)), large(cv::Size(320, 240));
  return width == 160 ? small : large;
}

// Circles of radius 2-30 px (×2 at 320×240) over clutter (the frames of the circle benchmarks).
struct CircleFrames {
  std::vector<synthetic::CircleScene> scenes;
  explicit CircleFrames(cv::Size size) {
    const double k = size.width / 160.0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      std::vector<double> radii{2, 3, 4.5, 7, 10, 15, 22};
      for (double& r : radii) r *= k;
      scenes.push_back(synthetic::makeCircleScene(size, radii, 60, 2.0, seed));
    }
  }
  // Fraction of circles with a detection whose centre is within max(2 px, 0.3 r) and radius within
  // a factor 1.5; and the same for the small circles.
  template <typename Regions>
  void score(const std::vector<Regions>& found, double& recall, double& small_recall, double k) const {
    int n = 0, hit = 0, ns = 0, hs = 0;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      for (const synthetic::Circle& c : scenes[i].circles) {
        bool ok = false;
        for (const auto& r : found[i]) {
          const double d = std::hypot(r[0] - c.centre.x(), r[1] - c.centre.y());
          ok |= d <= std::max(2.0 * k, 0.3 * c.radius) && r[2] < 1.5 * c.radius && r[2] > c.radius / 1.5;
        }
        ++n;
        hit += ok;
        if (c.radius <= 10 * k) {
          ++ns;
          hs += ok;
        }
      }
    }
    recall = double(hit) / n;
    small_recall = double(hs) / ns;
  }
};

const CircleFrames& circleFrames(int width) {
  static const CircleFrames small(cv::Size(160, 120)), large(cv::Size(320, 240));
  return width == 160 ? small : large;
}

void BM_AffineMotionModel(benchmark::State& state) {
  const MotionFrames& f = motionFrames(int(state.range(0)));
  AffineMotionModel model;
  for (auto _ : state) {
    const MotionEstimate& e = model.estimate(f.pair.prev, f.pair.next);
    benchmark::DoNotOptimize(e.A.data());
  }
  const MotionEstimate& e = model.last();
  state.counters["epe_px"] = f.epe(e.A);
  state.counters["edges"] = double(e.edges.size());
}
BENCHMARK(BM_AffineMotionModel)->Arg(160)->Arg(320)->Unit(benchmark::kMillisecond);

void BM_InterestRegions(benchmark::State& state) {
  const CircleFrames& f = circleFrames(int(state.range(0)));
  InterestRegions ir;
  std::vector<std::vector<std::array<double, 3>>> found(f.scenes.size());
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& regions = ir.detect(f.scenes[i % f.scenes.size()].image);
    benchmark::DoNotOptimize(regions.data());
    ++i;
  }
  for (std::size_t s = 0; s < f.scenes.size(); ++s) {
    for (const InterestRegion& r : ir.detect(f.scenes[s].image)) {
      found[s].push_back({r.centre.x(), r.centre.y(), r.radius});
    }
  }
  double recall = 0, small = 0;
  f.score(found, recall, small, state.range(0) / 160.0);
  state.counters["recall"] = recall;
  state.counters["small_recall"] = small;
}
BENCHMARK(BM_InterestRegions)->Arg(160)->Arg(320)->Unit(benchmark::kMillisecond);

// The attention pipeline of Fig. 6-1: the motion model's weighted edges feed InterestRegions.
void BM_MotionPlusInterest(benchmark::State& state) {
  const MotionFrames& f = motionFrames(int(state.range(0)));
  AffineMotionModel model;
  InterestRegions ir;
  for (auto _ : state) {
    const MotionEstimate& e = model.estimate(f.pair.prev, f.pair.next);
    const auto& regions = ir.detect(e.edges, f.pair.prev.size());
    benchmark::DoNotOptimize(regions.data());
  }
  state.counters["epe_px"] = f.epe(model.last().A);
}
BENCHMARK(BM_MotionPlusInterest)->Arg(160)->Arg(320)->Unit(benchmark::kMillisecond);

// Peer: Canny edges → at most 2000 edge points → pyramidal Lucas-Kanade → RANSAC affine.
void BM_PeerLkAffine(benchmark::State& state) {
  const MotionFrames& f = motionFrames(int(state.range(0)));
  cv::Mat edges, A;
  std::vector<cv::Point2f> p0, p1, a, b;
  std::vector<std::uint8_t> status;
  std::vector<float> err;
  for (auto _ : state) {
    cv::Canny(f.pair.prev, edges, 50, 150);
    p0.clear();
    for (int y = 0; y < edges.rows; ++y) {
      const std::uint8_t* row = edges.ptr<std::uint8_t>(y);
      for (int x = 0; x < edges.cols; ++x) {
        if (row[x]) p0.emplace_back(float(x), float(y));
      }
    }
    const std::size_t stride = std::max<std::size_t>(1, p0.size() / 2000);
    a.clear();
    for (std::size_t i = 0; i < p0.size(); i += stride) a.push_back(p0[i]);
    cv::calcOpticalFlowPyrLK(f.pair.prev, f.pair.next, a, p1, status, err);
    b.clear();
    std::vector<cv::Point2f> src;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (status[i]) {
        src.push_back(a[i]);
        b.push_back(p1[i]);
      }
    }
    A = cv::estimateAffine2D(src, b);
    benchmark::DoNotOptimize(A.data);
  }
  Mat23 M = identityAffine();
  if (!A.empty()) {
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 3; ++c) M(r, c) = A.at<double>(r, c);
    }
  }
  state.counters["epe_px"] = f.epe(M);
}
BENCHMARK(BM_PeerLkAffine)->Arg(160)->Arg(320)->Unit(benchmark::kMillisecond);

// Peer: dense Farnebäck flow, then an unweighted least-squares affine over the flow field.
void BM_PeerFarneback(benchmark::State& state) {
  const MotionFrames& f = motionFrames(int(state.range(0)));
  cv::Mat flow;
  for (auto _ : state) {
    cv::calcOpticalFlowFarneback(f.pair.prev, f.pair.next, flow, 0.5, 3, 15, 3, 5, 1.2, 0);
    benchmark::DoNotOptimize(flow.data);
  }
  // Accuracy (outside the timed loop): LS affine over every 4th pixel.
  Eigen::MatrixXd X(0, 3), Y(0, 2);
  std::vector<std::array<double, 5>> rows;
  for (int y = 0; y < flow.rows; y += 4) {
    for (int x = 0; x < flow.cols; x += 4) {
      const cv::Point2f d = flow.at<cv::Point2f>(y, x);
      rows.push_back({double(x), double(y), 1.0, x + d.x, y + d.y});
    }
  }
  X.resize(Eigen::Index(rows.size()), 3);
  Y.resize(Eigen::Index(rows.size()), 2);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    X.row(Eigen::Index(i)) << rows[i][0], rows[i][1], rows[i][2];
    Y.row(Eigen::Index(i)) << rows[i][3], rows[i][4];
  }
  const Eigen::MatrixXd sol = X.colPivHouseholderQr().solve(Y);
  state.counters["epe_px"] = f.epe(Mat23(sol.transpose()));
}
BENCHMARK(BM_PeerFarneback)->Arg(160)->Arg(320)->Unit(benchmark::kMillisecond);

// Peer: the gradient Hough transform for circles, tuned for these scenes.
void BM_PeerHoughCircles(benchmark::State& state) {
  const CircleFrames& f = circleFrames(int(state.range(0)));
  const double k = state.range(0) / 160.0;
  std::vector<cv::Vec3f> circles;
  auto run = [&](const cv::Mat& img) {
    cv::HoughCircles(img, circles, cv::HOUGH_GRADIENT, 1, 4 * k, 150, 12, int(std::lround(2 * k)),
                     int(std::lround(30 * k)));
  };
  std::size_t i = 0;
  for (auto _ : state) {
    run(f.scenes[i % f.scenes.size()].image);
    benchmark::DoNotOptimize(circles.data());
    ++i;
  }
  std::vector<std::vector<std::array<double, 3>>> found(f.scenes.size());
  for (std::size_t s = 0; s < f.scenes.size(); ++s) {
    run(f.scenes[s].image);
    for (std::size_t j = 0; j < std::min<std::size_t>(10, circles.size()); ++j) {
      found[s].push_back({circles[j][0], circles[j][1], circles[j][2]});
    }
  }
  double recall = 0, small = 0;
  f.score(found, recall, small, k);
  state.counters["recall"] = recall;
  state.counters["small_recall"] = small;
}
BENCHMARK(BM_PeerHoughCircles)->Arg(160)->Arg(320)->Unit(benchmark::kMillisecond);

}  // namespace

// libdomo's vision runs on one thread; OpenCV's peers are held to one thread too, so the CPU times
// compare one core with one core.
int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
