// The tool-use perception on rendered frames of the simulated Domo (thesis §9.1.2, §9.3): per frame
// pair, the motion model (§6.1) and the tip detection (the most salient measured edge, or the raw
// fastest point; InterestRegions' top 3 of the top 10 for the generalised tip), at 160×120 and 320×240;
// and TipEstimator (Eq. 9.5) end to end from the detections of a real wiggle. The frames and the
// detections are recorded once, in set-up, from a ToolWiggleRig (the spoon, or the paint roller for
// the generalised tip; realistic calibration error); the timed loops touch no simulator.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "domo/skills/tip_regions.hpp"
#include "domo/tip/tip_detection.hpp"
#include "domo/tip/tip_estimator.hpp"
#include "domo/tip/tip_size.hpp"
#include "domo/vision/affine_motion.hpp"
#include "support/broad_tip.hpp"

namespace {

using namespace domo;
namespace ex = domo::examples;

/// A wiggle of the spoon: 61 consecutive right-eye frames (2 s at 30 Hz) and the 300 detections and
/// configurations TipPerception collected from the whole wiggle.
struct Recording {
  std::vector<cv::Mat> frames320, frames160;
  vision::CameraIntrinsics camera;
  std::vector<tip::TipObservation> detections;
  Vec3 truth = Vec3::Zero();
  Recording() {
    ex::ToolWiggleSetup s;  // the spoon (the TipEstimate tests' set-up), realistic calibration error
    ex::ToolWiggleRig rig(s);
    camera = rig.robot.eyeIntrinsics();
    for (int i = 0; i < 30; ++i) rig.cycle();
    rig.fixture->wiggle = true;
    std::int64_t last = -1;
    for (int i = 0; i < 2000 && rig.estimate->latest().sequence == 0; ++i) {
      rig.cycle();
      const std::int64_t fi = rig.robot.latestFrameIndex(robot::Eye::right);
      if (i > 100 && fi != last && frames320.size() < 61 && (last < 0 || fi == last + 1)) {
        frames320.push_back(rig.robot.latestFrame(robot::Eye::right).image.clone());
        cv::Mat small;
        cv::resize(frames320.back(), small, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
        frames160.push_back(small);
      }
      last = fi;
    }
    for (const skills::TipDetectionRecord& r : rig.perception->detections()) detections.push_back(r.observation);
    truth = rig.trueTipH();
  }
};

const Recording& recording() {
  static const Recording r;
  return r;
}

/// The paint roller's wiggle with the generalised tip: its 600 interest-region detections.
struct RegionRecording {
  std::vector<tip::InterestDetection> regions;
  vision::CameraIntrinsics camera;
  Vec3 truth = Vec3::Zero();
  RegionRecording() {
    const ex::BroadTipObject o = ex::broadTipObject("paint_roller");
    ex::ToolWiggleRig rig(ex::broadTipSetup(o, o.nominal_shift, 0.0, false, 1));
    camera = rig.robot.eyeIntrinsics();
    rig.wiggleUntilEstimated(20.0);
    for (const skills::TipRegionRecord& r : rig.perception->interestDetections()) regions.push_back(r.detection);
    truth = rig.trueTipH();
  }
};

const RegionRecording& regionRecording() {
  static const RegionRecording r;
  return r;
}

enum class Detector { motion_weight, raw_speed, interest_regions };

void runFrontEnd(benchmark::State& state, Detector detector) {
  const Recording& rec = recording();
  const std::vector<cv::Mat>& frames = state.range(0) == 160 ? rec.frames160 : rec.frames320;
  vision::AffineMotionModel model;
  skills::GeneralisedTipOptions options;
  static const body::RobotModel body_model = body::RobotModel::loadDefault();
  skills::TipRegionCollector regions(options, tip::TipEstimatorParams{}, body_model, body::Side::right);
  std::vector<tip::MotionEdge> edges;
  std::size_t k = 0;
  int detections = 0, pairs = 0;
  for (auto _ : state) {
    const std::size_t i = k++ % (frames.size() - 1);
    if (i == 0) regions.clear();
    const vision::MotionEstimate& m = model.estimate(frames[i], frames[i + 1]);
    ++pairs;
    if (m.status != Status::ok) continue;
    if (detector == Detector::motion_weight) {
      for (const vision::SalientPoint& sp : m.salient) {  // as TipPerception does (§9.1.2)
        if (sp.pixel == sp.prev_pixel) continue;
        ++detections;
        benchmark::DoNotOptimize(sp.pixel);
        break;
      }
    } else if (detector == Detector::raw_speed) {
      edges.clear();
      for (std::size_t e = 0; e < m.edges.size(); ++e)
        if (m.motion[e].matched)
          edges.push_back(tip::MotionEdge{Vec2(m.edges[e].u, m.edges[e].v), Vec2(m.motion[e].du, m.motion[e].dv), 1.0});
      const Stamped<Vec2> d = tip::detectFastestPoint(edges, m.A, tip::TipDetectionParams{}, 0.0);
      detections += d.ok();
      benchmark::DoNotOptimize(d);
    } else {
      detections += regions.add(m, frames[i].size(), Iso3::Identity(), std::int64_t(i), 0.0);
    }
  }
  state.counters["detections_per_pair"] = pairs ? double(detections) / pairs : 0.0;
  state.counters["edges"] = double(model.last().edges.size());
}

void BM_TipFrontEndMotionWeight(benchmark::State& s) { runFrontEnd(s, Detector::motion_weight); }
void BM_TipFrontEndRawSpeed(benchmark::State& s) { runFrontEnd(s, Detector::raw_speed); }
void BM_TipFrontEndInterestRegions(benchmark::State& s) { runFrontEnd(s, Detector::interest_regions); }
BENCHMARK(BM_TipFrontEndMotionWeight)->Arg(160)->Arg(320)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TipFrontEndRawSpeed)->Arg(160)->Arg(320)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TipFrontEndInterestRegions)->Arg(160)->Arg(320)->Unit(benchmark::kMillisecond);

// Eq. 9.5 from the 300 detections of the spoon's rendered wiggle (Ceres, the front end's estimator).
void BM_TipMleRendered300(benchmark::State& state) {
  const Recording& rec = recording();
  tip::TipEstimator est(rec.camera);
  Stamped<tip::TipEstimate> r;
  for (auto _ : state) {
    r = est.estimate(rec.detections);
    benchmark::DoNotOptimize(r);
  }
  state.counters["detections"] = double(rec.detections.size());
  state.counters["inliers"] = r.value.inliers;
  state.counters["ok"] = r.ok();
  state.counters["error_mm"] = 1e3 * (r.value.x_H - rec.truth).norm();
}
BENCHMARK(BM_TipMleRendered300)->Unit(benchmark::kMicrosecond);

// §9.3 from the paint roller's 600 interest-region detections: x̂_t (Eq. 9.5, without the hand's volume
// in the prior) and the size.
void BM_GeneralisedTipRendered600(benchmark::State& state) {
  const RegionRecording& rec = regionRecording();
  const std::vector<tip::TipObservation> obs = tip::toTipObservations(rec.regions);
  tip::TipEstimator est(rec.camera);
  Stamped<tip::TipEstimate> r;
  Stamped<tip::TipSize> size;
  for (auto _ : state) {
    r = est.estimate(obs);
    size = tip::estimateTipSize(rec.camera, r.value.x_H, rec.regions);
    benchmark::DoNotOptimize(size);
  }
  state.counters["detections"] = double(obs.size());
  state.counters["ok"] = r.ok();
  state.counters["error_mm"] = 1e3 * (r.value.x_H - rec.truth).norm();
  state.counters["size_mm"] = 1e3 * size.value.diameter;
}
BENCHMARK(BM_GeneralisedTipRendered600)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
