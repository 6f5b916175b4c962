// The experiments of thesis chapter 9 on synthetic data with ground truth (domo/tip/synthetic_wrist.hpp):
//   §9.1.4  tool tip estimation (Fig. 9-4, Fig. 9-5): per tool, 500 samples of the wrist ramped to
//           random poses within ±60°, split 400 train / 100 test; the tip estimated from motion-style
//           detections (5 px noise, 50 % false detections) and from noise-free ("hand-labelled")
//           detections through a deliberately miscalibrated kinematic model; the mean pixel error of
//           the predicted tip on the test set and the 3D error; Ceres against Nelder-Mead;
//   §9.3    the generalised tip and its size (Fig. 9-10) for a bottle, a cup and a brush;
//   §9.4.2  task priors for four categories of three objects (Fig. 9-13, 9-14).
// Writes <out>/tip_estimation.md and the pictures <out>/tip_*.png.
//
//   domo_tip_experiment [out_dir=docs/experiments]
#include <algorithm>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "domo/tip/ray_geometry.hpp"
#include "domo/tip/task_prior.hpp"
#include "domo/tip/tip_estimator.hpp"
#include "domo/tip/tip_size.hpp"
#include "domo/tip/synthetic_wrist.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/text.hpp"

namespace {

using namespace domo;
using namespace domo::tip;
using namespace domo::tip::synthetic;
using domo::examples::fixed;

constexpr std::uint64_t kSeed = 2007;

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
std::string vec(const Vec3& v) {  // in mm
  return "(" + fixed(1e3 * v.x(), 0) + ", " + fixed(1e3 * v.y(), 0) + ", " + fixed(1e3 * v.z(), 0) + ")";
}
// CPU time per call, µs (steadier than the wall clock on a shared machine).
template <typename F>
double microseconds(F&& f, int repeats) {
  const std::clock_t t0 = std::clock();
  for (int i = 0; i < repeats; ++i) f();
  return 1e6 * static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC / repeats;
}

// The estimator refined with Nelder-Mead (the thesis's method), compared with the default Ceres one.
TipEstimatorParams nelderMeadParams() {
  TipEstimatorParams p;
  p.refiner = TipRefiner::nelder_mead;
  return p;
}

// ------------------------------------------------------------------------------------------------
// §9.1.4

struct ToolResult {
  Tool tool;
  Vec3 motion_estimate, labelled_estimate;
  double motion_px = 0, labelled_px = 0;  // mean test-set pixel errors
  double raw_px = 0;                      // % of raw motion detections within 15 px of the label
  double motion_mm = 0, labelled_mm = 0, nocal_mm = 0;
  double worst_stddev_mm = 0;
  int inliers = 0, test_samples = 0;
  double lm_us = 0, nm_us = 0, lm_nm_mm = 0;
  int lm_evals = 0, nm_evals = 0;
  bool all_ok = false;  // the four estimates (motion and labelled, both refiners, exact model) were ok
  std::vector<TipObservation> labelled_train, motion_train;
};

ToolResult runTool(const Tool& tool, int index, const WristRig& rig, const WristRig& exact) {
  ToolResult r;
  r.tool = tool;
  Rng rng(kSeed + 100 * index);
  const auto samples = rig.ramp(500, rng);
  std::vector<int> order(samples.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng.engine());  // 400 train / 100 test at random
  std::vector<TipObservation> motion, labelled, motion_exact;
  for (int k = 0; k < 400; ++k) {
    const WristSample& s = samples[static_cast<std::size_t>(order[k])];
    motion.push_back(detectTip(rig, s, tool.tip, {}, rng));
    if (const auto px = rig.trueProjection(s, tool.tip)) labelled.push_back({*px, s.T_C_H_model});
    // The same detection through the exact kinematic model (for the 3D error without calibration error).
    const WristSample e = exact.sample(s.time, s.roll, s.pitch);
    motion_exact.push_back({motion.back().pixel, e.T_C_H_model});
  }
  TipEstimator lm(rig.camera().intrinsics());
  TipEstimator nm(rig.camera().intrinsics(), nelderMeadParams());
  const auto a = lm.estimate(motion);
  const auto b = lm.estimate(labelled);
  const auto c = nm.estimate(motion);
  const auto d = lm.estimate(motion_exact);
  r.motion_estimate = a.value.x_H;
  r.labelled_estimate = b.value.x_H;
  r.motion_mm = 1e3 * (a.value.x_H - tool.tip).norm();
  r.labelled_mm = 1e3 * (b.value.x_H - tool.tip).norm();
  r.nocal_mm = 1e3 * (d.value.x_H - tool.tip).norm();
  r.worst_stddev_mm = 1e3 * a.value.worst_stddev;
  r.inliers = a.value.inliers;
  r.lm_nm_mm = 1e3 * (a.value.x_H - c.value.x_H).norm();
  r.lm_evals = a.value.evaluations;
  r.nm_evals = c.value.evaluations;
  r.lm_us = microseconds([&] { lm.estimate(motion); }, 400);
  r.nm_us = microseconds([&] { nm.estimate(motion); }, 100);
  r.all_ok = a.ok() && b.ok() && c.ok() && d.ok();
  if (!r.all_ok) {
    std::fprintf(stderr, "%s: estimate not ok (%s, %s, %s, %s)\n", tool.name.c_str(),
                 std::string(toString(a.status)).c_str(), std::string(toString(b.status)).c_str(),
                 std::string(toString(c.status)).c_str(), std::string(toString(d.status)).c_str());
  }
  // Test set: the predicted tip, through the model, against the hand label (the true projection).
  std::vector<double> em, el, raw;
  for (int k = 400; k < 500; ++k) {
    const WristSample& s = samples[static_cast<std::size_t>(order[k])];
    const auto label = rig.trueProjection(s, tool.tip);
    if (!label) continue;
    const auto pm = rig.camera().project(s.T_C_H_model * r.motion_estimate);
    const auto pl = rig.camera().project(s.T_C_H_model * r.labelled_estimate);
    if (pm) em.push_back((*pm - *label).norm());
    if (pl) el.push_back((*pl - *label).norm());
    raw.push_back((detectTip(rig, s, tool.tip, {}, rng).pixel - *label).norm() < 15.0 ? 100.0 : 0.0);
  }
  r.motion_px = mean(em);
  r.labelled_px = mean(el);
  r.raw_px = mean(raw);
  r.test_samples = static_cast<int>(em.size());
  r.labelled_train = labelled;
  r.motion_train = motion;
  return r;
}

// Fig. 9-4: the detection rays in {H} meeting at the estimate, seen by a virtual camera.
void drawRays(const std::string& path, const WristRig& rig, const ToolResult& r) {
  const int W = 640, H = 480;
  cv::Mat img(H, 2 * W, CV_8UC3, cv::Scalar(24, 24, 24));
  // Virtual camera in {H}: looking at the estimate from 0.45 m along a fixed oblique direction.
  const Vec3 target = r.motion_estimate;
  const Vec3 dir = Vec3(0.6, -0.35, 0.7).normalized();
  const Vec3 eye = target + 0.45 * dir;
  const Vec3 z = (target - eye).normalized();
  const Vec3 x = z.cross(Vec3(0, 0, 1)).normalized();
  const Vec3 y = z.cross(x);
  auto project = [&](const Vec3& p, int panel) -> cv::Point2d {
    const Vec3 q = p - eye;
    const double zc = std::max(1e-3, q.dot(z));
    return cv::Point2d(panel * W + W / 2 + 700.0 * q.dot(x) / zc, H / 2 + 700.0 * q.dot(y) / zc);
  };
  const std::vector<TipObservation>* sets[2] = {&r.labelled_train, &r.motion_train};
  const char* titles[2] = {"hand-labelled detections", "motion detections (50% false)"};
  for (int panel = 0; panel < 2; ++panel) {
    cv::Mat roi = img(cv::Rect(panel * W, 0, W, H));
    int k = 0;
    for (const TipObservation& o : *sets[panel]) {
      if (k++ % 2) continue;  // every other ray keeps the picture readable
      const Ray ray = handRay(rig.camera(), o.pixel, o.T_C_H);
      const double alpha = std::max(0.05, (target - ray.origin).dot(ray.direction));
      const Vec3 a = ray.origin + (alpha - 0.12) * ray.direction;
      const Vec3 b = ray.origin + (alpha + 0.08) * ray.direction;
      cv::line(img, project(a, panel), project(b, panel), cv::Scalar(230, 230, 230), 1, cv::LINE_AA);
    }
    // The hand frame's axes (x red, y green, z blue), 5 cm long, and the palm centre.
    const Vec3 o = Vec3::Zero();
    cv::line(img, project(o, panel), project(Vec3(0.05, 0, 0), panel), cv::Scalar(60, 60, 255), 2, cv::LINE_AA);
    cv::line(img, project(o, panel), project(Vec3(0, 0.05, 0), panel), cv::Scalar(60, 255, 60), 2, cv::LINE_AA);
    cv::line(img, project(o, panel), project(Vec3(0, 0, 0.05), panel), cv::Scalar(255, 120, 60), 2, cv::LINE_AA);
    const Vec3 est = panel == 0 ? r.labelled_estimate : r.motion_estimate;
    cv::circle(img, project(r.tool.tip, panel), 6, cv::Scalar(0, 200, 0), 2, cv::LINE_AA);
    cv::circle(img, project(est, panel), 5, cv::Scalar(255, 90, 0), cv::FILLED, cv::LINE_AA);
    cv::putText(roi, titles[panel], cv::Point(12, 24), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
    cv::putText(roi, r.tool.name + ": estimate (blue), true tip (green ring), {H} axes", cv::Point(12, H - 14),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(200, 200, 200), 1, cv::LINE_AA);
  }
  examples::writeImage(path, img);
}

// A grouped bar chart (Fig. 9-5, Fig. 9-10 style).
void drawBars(const std::string& path, const std::string& title, const std::vector<std::string>& labels,
              const std::vector<std::vector<double>>& series, const std::vector<std::string>& legend,
              const std::string& unit) {
  const int W = 900, H = 420, left = 60, bottom = 110, top = 40;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  double vmax = 1.0;
  for (const auto& s : series) vmax = std::max(vmax, *std::max_element(s.begin(), s.end()));
  vmax = std::ceil(1.25 * vmax / 5.0) * 5.0;  // headroom for the legend
  const double plot_h = H - bottom - top;
  const double group = (W - left - 20.0) / labels.size();
  const double bar = group * 0.8 / series.size();
  const cv::Scalar colours[3] = {cv::Scalar(90, 60, 30), cv::Scalar(200, 170, 140), cv::Scalar(80, 150, 80)};
  for (int t = 0; t <= 5; ++t) {
    const int yy = static_cast<int>(H - bottom - plot_h * t / 5.0);
    cv::line(img, cv::Point(left, yy), cv::Point(W - 20, yy), cv::Scalar(225, 225, 225), 1);
    cv::putText(img, fixed(vmax * t / 5.0, 0), cv::Point(10, yy + 4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  for (std::size_t g = 0; g < labels.size(); ++g) {
    for (std::size_t s = 0; s < series.size(); ++s) {
      const double x0 = left + g * group + 0.1 * group + s * bar;
      const double h = plot_h * series[s][g] / vmax;
      cv::rectangle(img, cv::Point2d(x0, H - bottom - h), cv::Point2d(x0 + bar - 2, H - bottom), colours[s % 3],
                    cv::FILLED);
    }
    cv::Mat text(20, static_cast<int>(bottom) - 10, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(text, labels[g], cv::Point(2, 14), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(text, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int xc = static_cast<int>(left + g * group + group / 2 - 10);
    rotated.copyTo(img(cv::Rect(xc, H - bottom + 5, rotated.cols, rotated.rows)));
  }
  cv::putText(img, title + " (" + unit + ")", cv::Point(left, 24), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0),
              1, cv::LINE_AA);
  for (std::size_t s = 0; s < legend.size(); ++s) {
    const int x0 = W - 330, y0 = 14 + 18 * static_cast<int>(s);
    cv::rectangle(img, cv::Point(x0, y0), cv::Point(x0 + 14, y0 + 12), colours[s % 3], cv::FILLED);
    cv::putText(img, legend[s], cv::Point(x0 + 20, y0 + 11), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  examples::writeImage(path, img);
}

// ------------------------------------------------------------------------------------------------
// §9.3: per frame pair, InterestRegions' top 10 regions — the tip's region among false ones — and
// the fastest-moving point, which for a broad tip lies somewhere on its rim.

struct GeneralisedResult {
  std::string name;
  double diameter_true = 0, diameter_est = 0, diameter_sd = 0;
  double regions_px = 0, motion_px = 0, labelled_px = 0;
  int detections = 0, probable = 0;
};

GeneralisedResult runGeneralised(const Tool& tool, const WristRig& rig, std::uint64_t seed) {
  GeneralisedResult g;
  g.name = tool.name;
  g.diameter_true = tool.tip_diameter;
  Rng rng(seed);
  const auto samples = rig.ramp(300, rng);  // ~200 detections over ~5 s (§9.3.1), then a test set
  const auto& k = rig.camera().intrinsics();
  std::vector<InterestDetection> regions_all;
  std::vector<TipObservation> motion, labelled;
  for (std::size_t i = 0; i < 67; ++i) {
    const WristSample& s = samples[i * 3];
    const Vec3 p = s.T_C_H * tool.tip;
    const auto px = rig.trueProjection(s, tool.tip);
    const double r_true = tool.tip_diameter * k.f / (2.0 * p.z());
    std::vector<InterestDetection> frame;
    for (int j = 0; j < 10; ++j) {  // the top 10 regions of this frame pair
      InterestDetection d;
      d.T_C_H = s.T_C_H_model;
      if (j == 0 && px) {  // the tip's region: centre and radius with 3 px / 10 % error
        d.pixel = *px + Vec2(rng.normal(0, 3), rng.normal(0, 3));
        d.radius = r_true * (1.0 + rng.normal(0, 0.1));
        d.response = rng.uniform(0.6, 1.0);
      } else {  // edges of the moving hand and the background
        d.pixel = Vec2(rng.uniform(0, k.width), rng.uniform(0, k.height));
        d.radius = rng.uniform(2.0, 30.0);
        d.response = rng.uniform(0.0, 0.8);
      }
      frame.push_back(d);
    }
    for (const auto& d : selectTipRegions(frame)) regions_all.push_back(d);
    // The fastest-moving point: a point of the rim, half the time; a false detection otherwise.
    if (px && rng.bernoulli(0.5)) {
      const double a = rng.uniform(0, 2 * M_PI);
      motion.push_back(
          {*px + r_true * Vec2(std::cos(a), std::sin(a)) + Vec2(rng.normal(0, 3), rng.normal(0, 3)), s.T_C_H_model});
    } else {
      motion.push_back({Vec2(rng.uniform(0, k.width), rng.uniform(0, k.height)), s.T_C_H_model});
    }
    if (px) labelled.push_back({*px, s.T_C_H_model});
  }
  g.detections = static_cast<int>(regions_all.size());
  TipEstimator est(k);
  const auto xr = est.estimate(toTipObservations(regions_all));
  const auto xm = est.estimate(motion);
  const auto xl = est.estimate(labelled);
  const auto size = estimateTipSize(k, xr.value.x_H, regions_all);
  g.diameter_est = size.value.diameter;
  g.diameter_sd = size.value.stddev;
  g.probable = size.value.probable;
  std::vector<double> er, em, el;
  for (std::size_t i = 201; i < samples.size(); ++i) {  // test samples after the training motion
    const auto label = rig.trueProjection(samples[i], tool.tip);
    if (!label) continue;
    auto err = [&](const Vec3& x) { return (*rig.camera().project(samples[i].T_C_H_model * x) - *label).norm(); };
    er.push_back(err(xr.value.x_H));
    em.push_back(err(xm.value.x_H));
    el.push_back(err(xl.value.x_H));
  }
  g.regions_px = mean(er);
  g.motion_px = mean(em);
  g.labelled_px = mean(el);
  return g;
}

// ------------------------------------------------------------------------------------------------
// §9.4.2

struct PriorTrial {
  double error = 1.0;  // m, x_q to the nearest of the category's tips
  TaskPrior prior{"x"};
  TaskPriorClusters clusters;
};

PriorTrial priorTrial(const TaskCategory& cat, const WristRig& rig, int trial, bool drop) {
  std::vector<std::vector<TipObservation>> objects;
  for (std::size_t k = 0; k < cat.objects.size(); ++k) {
    Rng rng(kSeed + 1000 * trial + 10 * k);
    std::vector<TipObservation> obs;
    for (const auto& s : rig.ramp(50, rng)) obs.push_back(detectForPrior(rig, s, cat.objects[k].tip, {}, rng));
    objects.push_back(obs);
  }
  TaskPriorParams p;
  p.drop_hand_cluster = drop;
  PriorTrial t;
  t.prior = TaskPrior::learn(cat.name, rig.camera().intrinsics(), objects, p, &t.clusters);
  if (t.prior.expectedTip()) {
    for (const auto& o : cat.objects) t.error = std::min(t.error, (*t.prior.expectedTip() - o.tip).norm());
  }
  return t;
}

// Fig. 9-14: candidates of X_q in {H} (x–y and y–z projections), kept (red) and dropped (grey), x_q
// (yellow), the category's tips (green).
void drawPriors(const std::string& path, const std::vector<TaskCategory>& cats, const std::vector<PriorTrial>& trials) {
  const int S = 300;
  cv::Mat img(2 * S, static_cast<int>(cats.size()) * S, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t c = 0; c < cats.size(); ++c) {
    for (int view = 0; view < 2; ++view) {
      const cv::Rect roi(static_cast<int>(c) * S, view * S, S, S);
      cv::rectangle(img, roi, cv::Scalar(200, 200, 200), 1);
      auto pt = [&](const Vec3& x) {  // 0.3 m across each panel, the hand at the panel's left-centre
        const double u = view == 0 ? x.x() : x.z();
        return cv::Point2d(roi.x + S / 2 + u * S / 0.3, roi.y + S - 20 - x.y() * S / 0.3);
      };
      for (const Vec3& x : trials[c].clusters.dropped) cv::circle(img, pt(x), 1, cv::Scalar(170, 170, 170), cv::FILLED);
      for (const Vec3& x : trials[c].clusters.kept) cv::circle(img, pt(x), 1, cv::Scalar(40, 40, 220), cv::FILLED);
      for (const auto& o : cats[c].objects) cv::circle(img, pt(o.tip), 5, cv::Scalar(0, 160, 0), 2, cv::LINE_AA);
      if (trials[c].prior.expectedTip()) {
        cv::circle(img, pt(*trials[c].prior.expectedTip()), 7, cv::Scalar(0, 220, 255), cv::FILLED, cv::LINE_AA);
        cv::circle(img, pt(*trials[c].prior.expectedTip()), 7, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      }
      cv::drawMarker(img, pt(Vec3::Zero()), cv::Scalar(0, 0, 0), cv::MARKER_CROSS, 10, 1);
      cv::putText(img, cats[c].name + (view == 0 ? "  (x right, y up)" : "  (z right, y up)"),
                  cv::Point(roi.x + 6, roi.y + 16), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1,
                  cv::LINE_AA);
    }
  }
  examples::writeImage(path, img);
}

}  // namespace

int runExperiments(const std::filesystem::path& out_dir);

int main(int argc, char** argv) {
  std::string out = (std::filesystem::path(DOMO_SOURCE_DATA_DIR) / ".." / "docs" / "experiments").string();
  CLI::App app{
      "The tip estimation experiments of thesis chapter 9 on synthetic data with ground truth: writes "
      "OUT_DIR/tip_estimation.md and OUT_DIR/tip_*.png.",
      "domo_tip_experiment"};
  app.add_option("out_dir", out, "output folder (default: docs/experiments of the source tree)");
  if (const auto code = domo::examples::parseCommandLine(app, argc, argv)) return *code;
  return domo::examples::reportErrors("domo_tip_experiment", [&] { return runExperiments(out); });
}

int runExperiments(const std::filesystem::path& out_dir) {
  namespace fs = std::filesystem;
  const domo::examples::OutputDir dir(out_dir);
  const fs::path& out = dir.path();
  const WristRig rig;                                  // the default calibration error
  const WristRig exact({}, CalibrationError::none());  // the same rig, modelled exactly
  const CalibrationError& ce = rig.calibrationError();

  // §9.1.4 -------------------------------------------------------------------------------------
  const auto tools = thesisTools();
  std::vector<ToolResult> results;
  for (std::size_t i = 0; i < tools.size(); ++i) {
    results.push_back(runTool(tools[i], static_cast<int>(i), rig, exact));
    std::printf("%-16s motion %5.1f px  labelled %5.1f px  3D %5.1f mm (no calibration error %4.1f mm)\n",
                tools[i].name.c_str(), results.back().motion_px, results.back().labelled_px, results.back().motion_mm,
                results.back().nocal_mm);
  }
  drawRays((out / "tip_rays.png").string(), rig, results[2]);
  {
    std::vector<std::string> names;
    std::vector<double> a, b;
    for (const auto& r : results) {
      names.push_back(r.tool.name);
      a.push_back(r.motion_px);
      b.push_back(r.labelled_px);
    }
    drawBars((out / "tip_prediction_error.png").string(), "Mean prediction error on the test set", names, {a, b},
             {"motion detections", "hand-labelled detections (baseline)"}, "pixels, 320x240");
  }

  // §9.3 ---------------------------------------------------------------------------------------
  std::vector<GeneralisedResult> gen;
  const Tool broad[3] = {tools[5], {"cup", Vec3(0.000, 0.100, 0.010), 0.070}, tools[9]};
  for (int i = 0; i < 3; ++i) gen.push_back(runGeneralised(broad[i], rig, kSeed + 7 * i));
  {
    std::vector<std::string> names;
    std::vector<double> a, b, c;
    for (const auto& g : gen) {
      names.push_back(g.name);
      a.push_back(g.labelled_px);
      b.push_back(g.regions_px);
      c.push_back(g.motion_px);
    }
    drawBars((out / "tip_generalised.png").string(), "Generalised tip: mean prediction error", names, {a, b, c},
             {"hand-labelled", "InterestRegions (top 3 of 10)", "fastest-moving point"}, "pixels");
  }

  // §9.4.2 -------------------------------------------------------------------------------------
  const auto cats = thesisTaskCategories();
  constexpr int kTrials = 20;
  struct PriorSummary {
    int ok_drop = 0, ok_keep = 0, ok_cal = 0;
    std::vector<double> e_drop, e_keep, e_cal;
  };
  std::vector<PriorSummary> ps(cats.size());
  std::vector<PriorTrial> shown;
  TaskPriorLibrary library;
  for (std::size_t c = 0; c < cats.size(); ++c) {
    for (int t = 0; t < kTrials; ++t) {
      PriorTrial d = priorTrial(cats[c], exact, t, true);
      const PriorTrial k = priorTrial(cats[c], exact, t, false);
      const PriorTrial m = priorTrial(cats[c], rig, t, true);
      ps[c].e_drop.push_back(d.error);
      ps[c].e_keep.push_back(k.error);
      ps[c].e_cal.push_back(m.error);
      ps[c].ok_drop += d.error < 0.03;
      ps[c].ok_keep += k.error < 0.03;
      ps[c].ok_cal += m.error < 0.03;
      if (t == 0) {
        library.add(d.prior);
        shown.push_back(std::move(d));
      }
    }
  }
  drawPriors((out / "tip_task_priors.png").string(), cats, shown);
  const fs::path prior_dir = fs::temp_directory_path() / "domo_tip_priors";
  fs::create_directories(prior_dir);
  library.save(prior_dir.string());
  const TaskPriorLibrary reloaded = TaskPriorLibrary::load(prior_dir.string());

  // Timing on one data set (the screwdriver, 300 detections).
  std::vector<TipObservation> bench;
  {
    Rng rng(42);
    for (const auto& s : rig.ramp(300, rng)) bench.push_back(detectTip(rig, s, tools[7].tip, {}, rng));
  }
  TipEstimator lm(rig.camera().intrinsics());
  TipEstimator nm(rig.camera().intrinsics(), nelderMeadParams());
  const double lm300 = microseconds([&] { lm.estimate(bench); }, 1000);
  const double nm300 = microseconds([&] { nm.estimate(bench); }, 200);

  // The significance test (docs/tip.md, step 4): 50 sets of 150 false detections, uniform over the
  // image, paired with the model poses of a wiggle — no tool at all.
  const int tools_ok =
      static_cast<int>(std::count_if(results.begin(), results.end(), [](const ToolResult& r) { return r.all_ok; }));
  // The same estimators with the significance test switched off (the protocol before it existed).
  auto withoutSignificance = [](TipEstimatorParams p) {
    p.min_inliers = 3;
    p.min_inlier_fraction = 0.0;
    p.min_log_likelihood_ratio = -1e300;
    p.log_likelihood_ratio_per_detection = 0.0;
    p.min_inlier_rotation = 0.0;
    return p;
  };
  TipEstimator lm_off(rig.camera().intrinsics(), withoutSignificance({}));
  TipEstimator nm_off(rig.camera().intrinsics(), withoutSignificance(nelderMeadParams()));
  int lm_rejected = 0, nm_rejected = 0, lm_off_ok = 0, nm_off_ok = 0;
  double random_llr_max = 0.0;
  for (int k = 0; k < 50; ++k) {
    Rng rng(kSeed + 100 + k);
    std::vector<TipObservation> noise;
    for (const auto& s : rig.ramp(150, rng)) noise.push_back(detectTip(rig, s, tools[7].tip, {5.0, 1.0}, rng));
    const auto a = lm.estimate(noise);
    const auto b = nm.estimate(noise);
    lm_rejected += a.status == Status::no_estimate;
    nm_rejected += b.status == Status::no_estimate;
    random_llr_max = std::max(random_llr_max, a.value.log_likelihood_ratio);
    lm_off_ok += lm_off.estimate(noise).ok();
    nm_off_ok += nm_off.estimate(noise).ok();
  }

  // The report --------------------------------------------------------------------------------
  std::ofstream md = dir.open("tip_estimation.md");
  md << "# Tip estimation experiments (thesis chapter 9)\n\n"
     << "Written by `domo_tip_experiment` (examples/tip_experiment.cpp); do not edit by hand. Synthetic data\n"
     << "with ground truth from `domo/tip/synthetic_wrist.hpp` (seed " << kSeed << "), described in docs/tip.md.\n\n"
     << "**What is simulated, and how: everything here is synthetic.** No image is rendered and no detector runs: the\n"
     << "detections are drawn from the noise model the estimator itself assumes (the true projection of the tip with\n"
     << "Gaussian pixel noise, or a false detection uniform over the image; §9.3's InterestRegions detections are\n"
     << "built from the true tip's projection and size). The numbers therefore measure the estimator and its\n"
     << "calibration sensitivity on its own model, not the robot; the rendered-image versions of Fig. 9-5, 9-9 and\n"
     << "9-10 (the simulated Domo wiggling a held tool before its eyes) are the tool-use work's, not this page's.\n\n"
     << "**Rig.** A 320×240 head camera (f = " << fixed(rig.camera().intrinsics().f) << " px) watches the hand "
     << fixed(rig.params().wrist_in_camera.norm(), 2)
     << " m away; the wrist roll and pitch are ramped smoothly to random\n"
     << "targets within ±60° (0.3-0.9 s per ramp) and sampled at 30 Hz. {H} has its origin at the palm centre, 9 cm\n"
     << "distal of the wrist centre.\n\n"
     << "**Calibration error.** The estimator sees the kinematic model, not the true chain: the camera pose is off by\n"
     << fixed(ce.camera_rotation * 180 / M_PI) << "° (axis "
     << "(0.6, −0.8, 0)) and " << fixed(1e3 * ce.camera_translation.norm())
     << " mm, and the wrist roll and pitch encoders by " << fixed(ce.roll_offset * 180 / M_PI) << "° and "
     << fixed(ce.pitch_offset * 180 / M_PI) << "°.\n\n";

  md << "## §9.1.4 Tool tip estimation (Fig. 9-4, Fig. 9-5), synthetic detections\n\n"
     << "Per tool: 500 samples, 400 for training and 100 for testing, split at random. Training detections are\n"
     << "either motion-style (the true projection + 5 px Gaussian noise, or with probability 0.5 — and whenever the\n"
     << "tip is out of view — a false detection uniform over the image) or hand-labelled (the exact projection).\n"
     << "x̂_t is estimated with `TipEstimator` (Eq. 9.5, σ_t = 5 px, σ_f = 150 px, m = 0.5) through the miscalibrated\n"
     << "model; on the test set the tip predicted through the model is compared with the hand label (the true\n"
     << "projection). The hand-labelled estimate is the baseline: its error is the kinematic calibration error "
        "alone.\n\n"
     << "| tool | tip in {H} (mm) | motion: test error (px) | hand-labelled: test error (px) | raw detections within "
        "15 px (%) | 3D error (mm) | 3D error, exact model (mm) | Cramér-Rao σ (mm) | probable detections |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<double> all_motion, all_lab, all_mm, all_nocal;
  for (const auto& r : results) {
    md << "| " << r.tool.name << " | " << vec(r.tool.tip) << " | " << fixed(r.motion_px) << " | "
       << fixed(r.labelled_px) << " | " << fixed(r.raw_px, 0) << " | " << fixed(r.motion_mm) << " | "
       << fixed(r.nocal_mm) << " | " << fixed(r.worst_stddev_mm) << " | " << r.inliers << " / 400 |\n";
    all_motion.push_back(r.motion_px);
    all_lab.push_back(r.labelled_px);
    all_mm.push_back(r.motion_mm);
    all_nocal.push_back(r.nocal_mm);
  }
  md << "| **mean** | | **" << fixed(mean(all_motion)) << "** | **" << fixed(mean(all_lab)) << "** | | **"
     << fixed(mean(all_mm)) << "** | **" << fixed(mean(all_nocal)) << "** | | |\n\n"
     << "![Mean prediction error per tool](tip_prediction_error.png)\n\n"
     << "As in Fig. 9-5, the motion-based estimate predicts the tip about as well as the hand-labelled baseline: the\n"
     << "false detections are absorbed by the mixture, and what remains is the calibration error. The 3D error\n"
     << "under this calibration error is " << fixed(*std::min_element(all_mm.begin(), all_mm.end()), 0) << "-"
     << fixed(*std::max_element(all_mm.begin(), all_mm.end()), 0)
     << " mm (the thesis reports 15-50 mm on Domo); with the exact\n"
     << "model it is " << fixed(*std::min_element(all_nocal.begin(), all_nocal.end())) << "-"
     << fixed(*std::max_element(all_nocal.begin(), all_nocal.end()))
     << " mm, within a few Cramér-Rao standard deviations.\n\n"
     << "![Detection rays in the hand frame](tip_rays.png)\n\n"
     << "Fig. 9-4 analogue for the " << results[2].tool.name
     << ": every other training detection drawn as its ray in {H}\n"
     << "(white) near the estimate (blue); the green ring is the true tip — the distance between the two is the\n"
     << "calibration error, since the rays are drawn through the model. Left: hand-labelled detections; right:\n"
     << "motion detections, half of them false — their rays scatter, while the true detections still meet at the\n"
     << "estimate.\n\n"
     << "**Ceres against Nelder-Mead** on each tool's motion detections (400, same start-point protocol):\n\n"
     << "| tool | Ceres (µs CPU) | Ceres evaluations | Nelder-Mead (µs CPU) | Nelder-Mead evaluations | ‖x̂_Ceres − "
        "x̂_NM‖ (mm) |\n"
     << "|---|---|---|---|---|---|\n";
  std::vector<double> ratio;
  for (const auto& r : results) {
    md << "| " << r.tool.name << " | " << fixed(r.lm_us, 0) << " | " << r.lm_evals << " | " << fixed(r.nm_us, 0)
       << " | " << r.nm_evals << " | " << fixed(r.lm_nm_mm, 3) << " |\n";
    ratio.push_back(r.nm_us / r.lm_us);
  }
  md << "\nNelder-Mead / Ceres CPU time: median " << fixed(median(ratio))
     << "× (a shared machine; `domo_bench_tip` measures\n"
     << "it with repetitions). On the benchmark's 300 detections: Ceres " << fixed(lm300, 0) << " µs, Nelder-Mead "
     << fixed(nm300, 0) << " µs of CPU time.\n\n"
     << "**Data without a tip.** On 50 sets of 150 false detections (uniform over the image, paired with the poses of "
        "a wiggle; no tool), the significance test rejected "
     << lm_rejected << "/50 with Ceres and " << nm_rejected << "/50 with Nelder-Mead (`no_estimate`; without the test "
     << lm_off_ok << "/50 and " << nm_off_ok
     << "/50 were `ok`). Their largest log-likelihood ratio against all-false was " << fixed(random_llr_max, 0)
     << " nats (threshold " << fixed(lm.params().min_log_likelihood_ratio, 0) << " + "
     << fixed(lm.params().log_likelihood_ratio_per_detection, 2) << " × 150 = "
     << fixed(lm.params().min_log_likelihood_ratio + lm.params().log_likelihood_ratio_per_detection * 150, 1)
     << "); on the tools above, " << tools_ok << " of " << results.size()
     << " had all four estimates (motion and hand-labelled, both refiners, exact model) `ok`.\n\n";

  md << "## §9.3 Generalised tip and tip size (Fig. 9-10), synthetic detections\n\n"
     << "Per frame pair, InterestRegions' ten strongest regions are simulated — the tip's region (centre with 3 px\n"
     << "noise, scale radius r_s = D f / 2z with 10 % noise, response 0.6-1) among nine false regions (response\n"
     << "0-0.8) — and the top three are kept as tip detections (≈200 over 67 frame pairs, §9.3.1). The fastest-moving\n"
     << "point, for these broad tips, is a point of the rim (or a false detection half of the time). The size is\n"
     << "2 r_s z_i / f averaged over detections with p(d_i | x̂_t, c_i) > ε = 4·10⁻⁵ px⁻².\n\n"
     << "| object | true tip size (mm) | estimated (mm) | spread (mm) | probable / detections | hand-labelled (px) | "
        "InterestRegions (px) | fastest point (px) |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : gen) {
    md << "| " << g.name << " | " << fixed(1e3 * g.diameter_true) << " | " << fixed(1e3 * g.diameter_est) << " | "
       << fixed(1e3 * g.diameter_sd) << " | " << g.probable << " / " << g.detections << " | " << fixed(g.labelled_px)
       << " | " << fixed(g.regions_px) << " | " << fixed(g.motion_px) << " |\n";
  }
  md << "\n![Generalised tip](tip_generalised.png)\n\n";

  md << "## §9.4.2 Task priors (Fig. 9-13, Fig. 9-14), synthetic detections\n\n"
     << "Four categories of three objects (tips in {H} below); per object 50 detections of the wrist protocol, of\n"
     << "which half fire on a fingertip of the hand (the hand hides the tip), 10 % are false and the rest are the tip\n"
     << "with 5 px noise. Ray pairs within k_ray = 10 mm and ≥ 15° of wrist rotation, a 64³ histogram over a 500 mm\n"
     << "cube, 50 mm < ‖x‖ < 500 mm, the 2-means dropping the cluster nearest the hand, x_q the heaviest bin.\n"
     << kTrials << " trials per category; a trial succeeds when x_q is within 30 mm of one of the category's tips.\n\n"
     << "| category | object tips in {H} (mm) | x_q, trial 0 (mm) | success (2-means) | median error (mm) | success "
        "without the 2-means | median error (mm) | success with the calibration error | median error (mm) |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t c = 0; c < cats.size(); ++c) {
    std::string tips;
    for (const auto& o : cats[c].objects) tips += (tips.empty() ? "" : ", ") + o.name + " " + vec(o.tip);
    const TaskPrior* back = reloaded.find(cats[c].name);
    md << "| " << cats[c].name << " | " << tips << " | "
       << (back && back->expectedTip() ? vec(*back->expectedTip()) : "none") << " | " << ps[c].ok_drop << "/" << kTrials
       << " | " << fixed(1e3 * median(ps[c].e_drop), 0) << " | " << ps[c].ok_keep << "/" << kTrials << " | "
       << fixed(1e3 * median(ps[c].e_keep), 0) << " | " << ps[c].ok_cal << "/" << kTrials << " | "
       << fixed(1e3 * median(ps[c].e_cal), 0) << " |\n";
  }
  md << "\n![Task priors](tip_task_priors.png)\n\n"
     << "Fig. 9-14 analogue (trial 0): candidates x_m of the kept cluster (red) and of the dropped cluster nearest "
        "the\n"
     << "hand (grey), the objects' tips (green rings), x_q (yellow); the cross is the palm centre, panels 0.3 m "
        "across.\n"
     << "The priors were saved per category and loaded back (`TaskPriorLibrary`) before the x_q column was read.\n\n"
     << "Without the 2-means the heaviest bin is often the hand's fingertip; with it x_q lands on the category's\n"
     << "tips. Under the calibration error the rays of one tip no longer meet within k_ray = 10 mm from views far\n"
     << "apart, and the prior degrades: the thesis's k_ray presumes a better-calibrated chain than this rig's.\n";
  md.close();
  std::printf("wrote %s\n", (out / "tip_estimation.md").string().c_str());
  return 0;
}
