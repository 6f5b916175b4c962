// Attention (thesis §6.3, §8.1.2): the per-detection and per-frame costs of the Sensory EgoSphere,
// the gaze arbitration, a spatial distribution and the block tracker.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "domo/attention/block_tracker.hpp"
#include "domo/attention/sensory_egosphere.hpp"
#include "domo/attention/spatial_distribution.hpp"
#include "domo/vision/synthetic_scene.hpp"

namespace {

using namespace domo;
using namespace domo::attention;

// One 30 Hz face detection at a pixel of unknown depth: ray-sphere intersection, {S} coordinates,
// low-pass filter and timeout.
void BM_SesUpdatePixel(benchmark::State& state) {
  SensoryEgoSphere ses(EgoSphereParams{Vec3(0.02, 0.0, 0.62)});
  const FeatureId face = ses.addFeature("face");
  const vision::PinholeCamera camera;
  Iso3 T_W_C = Iso3::Identity();
  Mat3 R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T_W_C.linear() = R;
  T_W_C.translation() = Vec3(0.03, 0.03, 0.62);
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 30;
    benchmark::DoNotOptimize(ses.updatePixel(face, Vec2(150.0 + std::fmod(t, 7.0), 100.0), camera, T_W_C, t));
  }
}
BENCHMARK(BM_SesUpdatePixel);

// One scheduler cycle of gaze arbitration among 8 writers.
void BM_GazeArbitration(benchmark::State& state) {
  GazeArbiter arb;
  std::vector<GazeWriterId> writers;
  for (int i = 0; i < 8; ++i) writers.push_back(arb.addWriter("writer" + std::to_string(i), i));
  double t = 0.0;
  for (auto _ : state) {
    for (GazeWriterId w : writers) arb.write(w, SesPoint{0.1 * w, 0.0, 1.0}, (w * 7 + int(t * 100)) % 5);
    t += 0.01;
    benchmark::DoNotOptimize(arb.arbitrate(t));
  }
}
BENCHMARK(BM_GazeArbitration);

// Adding one detection to a 100×100 spatial distribution holding state.range(0) live detections.
void BM_SpatialDistributionAdd(benchmark::State& state) {
  SpatialDistribution d(SpatialDistributionParams{100, 1e-6});
  Rng rng(1);
  double t = 0.0;
  for (int i = 0; i < state.range(0); ++i) d.add(SesPoint{rng.normal(0, 0.3), rng.normal(0, 0.2), 1.0}, t += 1e-3);
  for (auto _ : state) {
    t += 1e-3;
    benchmark::DoNotOptimize(d.add(SesPoint{std::fmod(t, 1.0) - 0.5, 0.1, 1.0}, t));
  }
}
BENCHMARK(BM_SpatialDistributionAdd)->Arg(1000)->Arg(60000);

// The argmax of Eq. 6.5 over the 10 000 bins.
void BM_SpatialDistributionArgmax(benchmark::State& state) {
  SpatialDistribution d(SpatialDistributionParams{100, 0.0});
  Rng rng(2);
  for (int i = 0; i < 5000; ++i) d.add(SesPoint{rng.normal(0, 0.3), rng.normal(0, 0.2), 1.0}, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(d.argmax());
}
BENCHMARK(BM_SpatialDistributionArgmax);

// One frame of the §8.1.2 face tracker at 160×120.
void BM_BlockTrackerUpdate(benchmark::State& state) {
  Rng rng(3);
  const cv::Mat a = vision::synthetic::randomTexture(cv::Size(160, 120), rng, 300, 1.0);
  cv::Mat b;
  a(cv::Rect(1, 1, 159, 119)).copyTo(b);
  cv::copyMakeBorder(b, b, 0, 1, 0, 1, cv::BORDER_REPLICATE);
  BlockTracker tracker;
  tracker.start(a, Vec2(80, 60), 0.0);
  double t = 0.0;
  bool odd = false;
  for (auto _ : state) {
    t += 1.0 / 30;
    benchmark::DoNotOptimize(tracker.update(odd ? a : b, t));
    odd = !odd;
  }
}
BENCHMARK(BM_BlockTrackerUpdate);

}  // namespace

BENCHMARK_MAIN();
