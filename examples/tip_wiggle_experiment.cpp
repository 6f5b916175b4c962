// domo_tip_wiggle_experiment: TipEstimate on the simulated Domo (thesis §9.1.4, Fig. 9-5), each tool of the
// scenario catalogue held with seeded grasp variation (±20° about the palm normal, ±50 mm along the axis,
// as §10.3.1 does), wiggled by WristWiggle in front of the right eye with the realistic calibration
// error, its tip found from the rendered frames. Per trial it records the estimate and how far it is
// from the truth (3D and as the Fig. 9-5 pixel prediction error), the same for the estimate from the
// true tip's projections (the thesis's hand-labelled baseline) and the raw detections' error (Fig. 9-7).
// Writes docs/experiments/tip_wiggle.md, tip_wiggle.png (Fig. 9-4: one wiggle's detections and the
// estimate on an eye frame) and tip_wiggle.jsonl; --detections DIR also keeps every trial's detections
// (the input of domo_learn_tip_priors).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "domo/core/random.hpp"
#include "domo/tip/tip_estimator.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/text.hpp"
#include "support/tool_wiggle.hpp"
#include "support/records.hpp"
#include "support/trials.hpp"

using namespace domo;
using json = nlohmann::json;

namespace {

/// A tool of the catalogue and where it is held: `grip` is the grasp's distance from the tool's middle
/// toward the handle end, as a fraction of the length (the tip's side sticks out).
struct Tool {
  const char* kind;
  double grip;
};
constexpr Tool kTools[] = {{"mixing_spoon", 0.3}, {"small_spoon", 0.3}, {"paint_brush", 0.3},
                           {"paint_roller", 0.3}, {"bottle", 0.0},      {"hose", 0.0}};

struct Spec {
  std::size_t trial = 0;
  Tool tool{};
  int rep = 0;
  double shift = 0.0;  // m
  double tilt = 0.0;   // rad
  std::uint64_t seed = 0;
};

std::vector<Spec> plan(int reps, std::uint64_t seed) {
  std::vector<Spec> specs;
  for (const Tool& t : kTools) {
    for (int r = 0; r < reps; ++r) {
      Spec s;
      s.trial = specs.size();
      s.tool = t;
      s.rep = r;
      s.seed = seed + 7919 * s.trial;
      specs.push_back(s);
    }
  }
  return specs;
}

double meanPredictionError(const Vec3& x_H, const std::vector<skills::TipDetectionRecord>& detections,
                           const std::map<std::int64_t, Vec2>& truth, const vision::PinholeCamera& camera) {
  double sum = 0.0;
  int n = 0;
  for (const skills::TipDetectionRecord& d : detections) {
    const auto it = truth.find(d.frame);
    if (it == truth.end()) continue;
    const auto k = camera.project(d.observation.T_C_H * x_H);
    if (!k) continue;
    sum += (*k - it->second).norm();
    ++n;
  }
  return n ? sum / n : -1.0;
}

cv::Mat wigglePicture(const examples::ToolWiggleRig& rig, const Stamped<Vec3>& tip) {
  cv::Mat img = rig.perception->frame().image.clone();
  const auto& detections = rig.perception->detections();
  for (const skills::TipDetectionRecord& d : detections)
    cv::circle(img, cv::Point2d(d.observation.pixel.x(), d.observation.pixel.y()), 1, cv::Scalar(0, 255, 0), -1);
  const vision::PinholeCamera camera(rig.robot.eyeIntrinsics());
  if (tip.ok() && !detections.empty())
    if (const auto k = camera.project(detections.back().observation.T_C_H * tip.value))
      cv::drawMarker(img, cv::Point2d(k->x(), k->y()), cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 14, 2);
  cv::resize(img, img, cv::Size(), 2.0, 2.0, cv::INTER_NEAREST);
  return img;
}

json runTrial(Spec spec, const std::string& detections_dir, const std::string& pictures_dir, std::mutex& image_mutex,
              cv::Mat& picture) {
  examples::ToolWiggleSetup setup;
  setup.kind = spec.tool.kind;
  const sim::ObjectSpec nominal = sim::objectDefaults(*sim::objectKindFromString(spec.tool.kind));
  const double L = nominal.length;
  Rng rng(spec.seed);
  const double grip = spec.tool.grip * L;
  const double reach = std::max(0.0, 0.5 * L - 0.03);  // the grasp stays on the object
  spec.shift = std::clamp(grip + rng.uniform(-0.05, 0.05), -reach, reach);
  spec.tilt = rng.uniform(-20.0, 20.0) * M_PI / 180.0;
  setup.shift = spec.shift;
  setup.tilt = spec.tilt;
  // The head fixates the middle between the hand and where a tool of this length held at its nominal grip
  // has its tip (the category's prior knowledge, not this grasp's truth).
  setup.gaze_H = Vec3(0.0, 0.5 * (0.5 * L + grip), 0.0);
  setup.calibration_seed = spec.seed;
  setup.wiggle.seed = spec.seed;
  examples::ToolWiggleRig rig(setup);
  const double t0 = rig.robot.time();
  const double wrist = rig.wiggleUntilEstimated(20.0);
  const double wiggle_time = rig.robot.time() - t0;
  const skills::ObjectTip& tip = rig.estimate->latest();
  const Stamped<tip::TipEstimate>& est = rig.perception->lastEstimate();
  const Vec3 truth = rig.trueTipH();
  const vision::PinholeCamera camera(rig.robot.eyeIntrinsics());
  const auto& detections = rig.perception->detections();

  json r = {{"trial", spec.trial},
            {"tool", spec.tool.kind},
            {"rep", spec.rep},
            {"seed", spec.seed},
            {"shift_mm", 1000 * spec.shift},
            {"tilt_deg", spec.tilt * 180 / M_PI},
            {"published", tip.sequence > 0},
            {"status", std::string(toString(tip.tip_H.status))},
            {"rejection", std::string(tip::toString(est.value.rejection))},
            {"detections", est.value.detections},
            {"inliers", est.value.inliers},
            {"estimate_ms", 1000 * rig.perception->lastEstimateSeconds()},
            {"wiggle_s", wiggle_time},
            {"wrist_mm", 1000 * wrist},
            {"in_hand", rig.robot.objectInHand("tool", body::Side::right)},
            {"true_tip_mm", {1000 * truth.x(), 1000 * truth.y(), 1000 * truth.z()}},
            {"near_10px", rig.detectionsNearTheTip(10.0)}};
  // Fig. 9-7: the raw detections' distance from the true tip's projection.
  std::vector<double> raw;
  for (const skills::TipDetectionRecord& d : detections) {
    const auto it = rig.trueTipPixels().find(d.frame);
    if (it != rig.trueTipPixels().end()) raw.push_back((d.observation.pixel - it->second).norm());
  }
  std::sort(raw.begin(), raw.end());
  r["raw_median_px"] = raw.empty() ? -1.0 : raw[raw.size() / 2];
  if (tip.tip_H.ok()) {
    r["tip_mm"] = {1000 * tip.tip_H.value.x(), 1000 * tip.tip_H.value.y(), 1000 * tip.tip_H.value.z()};
    r["error_mm"] = 1000 * (tip.tip_H.value - truth).norm();
    r["pixel_error"] = meanPredictionError(tip.tip_H.value, detections, rig.trueTipPixels(), camera);
  }
  // The hand-labelled baseline: the same configurations with the true tip's pixels as detections.
  std::vector<tip::TipObservation> labelled;
  for (const skills::TipDetectionRecord& d : detections) {
    const auto it = rig.trueTipPixels().find(d.frame);
    if (it != rig.trueTipPixels().end()) labelled.push_back(tip::TipObservation{it->second, d.observation.T_C_H});
  }
  tip::TipEstimator baseline(rig.robot.eyeIntrinsics(), rig.perception->params().estimator);
  const Stamped<tip::TipEstimate> b = baseline.estimate(labelled);
  r["baseline_status"] = std::string(toString(b.status));
  if (b.ok()) {
    r["baseline_error_mm"] = 1000 * (b.value.x_H - truth).norm();
    r["baseline_pixel_error"] = meanPredictionError(b.value.x_H, detections, rig.trueTipPixels(), camera);
  }
  if (!detections_dir.empty()) {
    std::ofstream f = examples::openForWriting(std::filesystem::path(detections_dir) /
                                               (std::string(spec.tool.kind) + "_" + std::to_string(spec.rep) + ".txt"));
    f << "# u v T_C_H (row-major 3x4)\n";
    for (const skills::TipDetectionRecord& d : detections) {
      f << d.observation.pixel.x() << ' ' << d.observation.pixel.y();
      const Eigen::Matrix<double, 3, 4> T = d.observation.T_C_H.matrix().topRows<3>();
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) f << ' ' << T(i, j);
      f << '\n';
    }
  }
  if (!pictures_dir.empty())
    examples::writeImage(
        std::filesystem::path(pictures_dir) / (std::string(spec.tool.kind) + "_" + std::to_string(spec.rep) + ".png"),
        wigglePicture(rig, tip.tip_H));
  if (spec.trial == 0 && tip.tip_H.ok()) {  // Fig. 9-4: the first spoon's detections and its estimate
    const std::lock_guard<std::mutex> lock(image_mutex);
    picture = wigglePicture(rig, tip.tip_H);
  }
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double mean(const std::vector<double>& v) {
  if (v.empty()) return -1.0;
  double s = 0.0;
  for (double x : v) s += x;
  return s / double(v.size());
}
std::string num(double v, int digits = 1) { return v < 0 ? "—" : examples::fixed(v, digits); }

void writeReport(const std::vector<json>& recs, const std::string& command, double wall,
                 const examples::OutputDir& out) {
  std::ostringstream md;
  md << "# TipEstimate on the simulated Domo (thesis §9.1.4, Fig. 9-5)\n\n"
     << "Generated by `" << command << "` from " << recs.size()
     << " trial records (`tip_wiggle.jsonl`, one JSON line per trial; `--from` remakes this page from them)"
     << (wall > 0 ? ", in " + examples::fixed(wall / 60.0, 1) + " min wall" : std::string()) << ".\n\n"
     << "## What is simulated, and how\n\n"
     << "Each tool of the scenario catalogue is put into the right hand by a test fixture (the simulator lays it "
        "across the palm and the fingers close on it; no hand-over), with seeded grasp variation: turned by up to "
        "±20° about the palm normal and shifted by up to ±50 mm along its axis from its nominal grip (§10.3.1). "
        "The arm holds a presentation posture 0.33 m in front of the right eye and the head fixates the middle of "
        "where a tool of that length would be (the category's knowledge, not this grasp's). WristWiggle then "
        "ramps the two wrist joints to random positions within ±60° (no tip prior) while TipEstimate collects "
        "300 detections from the rendered 320×240 right-eye frames: the motion model of §6.1 on each pair of "
        "consecutive frames, the most salient measured edge as the detection, the configuration from the joint "
        "angles the frame carries through the body model, and the MLE of Eq. 9.5 (Ceres) with the significance "
        "test. Every trial draws its own realistic calibration error (1° per head joint, 5 mm / 1° per eye "
        "mount, 2 % focal length). The true tip (the simulator's feature point of the object) and its true "
        "projection only score the trial.\n\n"
     << "Columns: **3D error** — ‖x̂_t − x_t‖ in {H}; **pixel error** — "
        "Fig. 9-5's measure, x̂_t projected through each detection's configuration (the robot's model) against "
        "the true tip's pixel in that frame, averaged over the wiggle; **baseline** — the same for the estimate "
        "from the true tip's projections in the same frames (the thesis's hand-labelled detections: what is left "
        "is the calibration error); **found** — estimates with status ok (the significance test passed); **raw** — the "
        "median distance of the raw detections from the true tip "
        "(Fig. 9-7); **near** — detections within 10 px of it.\n\n";
  md << "| tool | trials | dropped | found | 3D error (mm), median | pixel error (px), mean | baseline 3D (mm) | "
        "baseline pixel "
        "(px) | raw detection (px), median | near 10 px | estimate (ms), median |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, std::vector<const json*>> by;
  std::vector<std::string> order;
  for (const json& r : recs) {
    const std::string t = r.at("tool");
    if (!by.count(t)) order.push_back(t);
    by[t].push_back(&r);
  }
  int all = 0, all_found = 0;
  for (const std::string& t : order) {
    std::vector<double> err, px, berr, bpx, raw, near, ms;
    int found = 0, dropped = 0;
    for (const json* r : by[t]) {
      if (!r->at("in_hand").get<bool>()) {  // the fixture's grasp lost the tool: nothing in the hand to find
        ++dropped;
        continue;
      }
      if (r->at("status") == "ok") {
        ++found;
        err.push_back(r->at("error_mm"));
        px.push_back(r->at("pixel_error"));
      }
      if (r->contains("baseline_error_mm")) {
        berr.push_back(r->at("baseline_error_mm"));
        bpx.push_back(r->at("baseline_pixel_error"));
      }
      raw.push_back(r->at("raw_median_px"));
      near.push_back(100.0 * r->at("near_10px").get<double>() / std::max(1, r->at("detections").get<int>()));
      ms.push_back(r->at("estimate_ms"));
    }
    all += int(by[t].size()) - dropped;
    all_found += found;
    md << "| " << t << " | " << by[t].size() << " | " << dropped << " | " << found << " | " << num(median(err)) << " | "
       << num(mean(px)) << " | " << num(median(berr)) << " | " << num(mean(bpx)) << " | " << num(median(raw)) << " | "
       << num(mean(near), 0) << " % | " << num(median(ms), 2) << " |\n";
  }
  md << "\n"
     << all_found << " of " << all
     << " wiggles with the tool still in the hand gave a tip. **dropped**: the tool slid out of the fixture's grasp "
        "before or during the wiggle (the simulator's truth says so); those trials are left out of every other "
        "column — the wiggle then saw the empty hand.\n\n"
     << "**The thesis** (Fig. 9-5, a bar chart without printed values): the motion-based estimate \"performs "
        "favorably with respect to this baseline error\"; the 3D error \"typically varies between 15mm-50mm "
        "depending on the arm configuration\" (§9.1.4).\n\n";
  std::map<std::string, int> reasons;
  for (const json& r : recs)
    if (r.at("status") != "ok" && r.at("in_hand").get<bool>())
      ++reasons[r.at("status").get<std::string>() + " (" + r.at("rejection").get<std::string>() + ")"];
  if (!reasons.empty()) {
    md << "Wiggles without a tip, by reason:";
    for (const auto& [k, v] : reasons) md << " " << k << " " << v << ";";
    md << "\n\n";
  }
  md << "![One wiggle of the mixing spoon](tip_wiggle.png)\n\n"
     << "Fig. 9-4 analogue: the first mixing-spoon trial's 300 detections (green) on its last eye frame, and the "
        "estimated tip projected through that frame's configuration (red cross).\n";
  out.writeText("tip_wiggle.md", md.str());
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 30;
  std::uint64_t seed = 11;
  std::string report = DOMO_SOURCE_DATA_DIR "/../docs/experiments";
  std::string detections_dir, pictures_dir;
  examples::TrialOptions trials;
  trials.jobs = 2;
  CLI::App app{
      "TipEstimate on the simulated Domo over seeded grasps of each tool (thesis §9.1.4, Fig. 9-5): writes "
      "tip_wiggle.md, tip_wiggle.png and tip_wiggle.jsonl into the report folder.",
      "domo_tip_wiggle_experiment"};
  app.add_option("--reps", reps, "grasps per tool")->check(examples::wholeWithin(1, 200))->capture_default_str();
  app.add_option("--seed", seed, "seed of the grasps and calibration errors")->capture_default_str();
  app.add_option("--report", report, "report folder")->capture_default_str();
  app.add_option("--detections", detections_dir, "also write every trial's detections into this folder");
  app.add_option("--pictures", pictures_dir, "also write every trial's last eye frame with its detections here");
  examples::addTrialOptions(app, trials);
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_tip_wiggle_experiment", [&] {
    const examples::OutputDir out(report);
    if (!detections_dir.empty()) examples::createFolder(detections_dir);
    if (!pictures_dir.empty()) examples::createFolder(pictures_dir);
    std::mutex image_mutex;
    cv::Mat picture;
    const std::vector<Spec> specs = plan(reps, seed);
    const examples::TrialRun run =
        examples::runOrReadTrials(trials, specs.size(), out.file("tip_wiggle.jsonl").string(), [&](std::size_t k) {
          const json r = runTrial(specs[k], detections_dir, pictures_dir, image_mutex, picture);
          std::fprintf(stderr, "trial %zu: %s %d: %s, %s mm\n", k, specs[k].tool.kind, specs[k].rep,
                       r.at("status").get<std::string>().c_str(),
                       r.contains("error_mm") ? examples::fixed(r.at("error_mm").get<double>()).c_str() : "-");
          return r.dump();
        });
    if (!picture.empty()) examples::writeImage(out.file("tip_wiggle.png"), picture);
    const std::vector<std::string>& lines = run.lines;
    const double wall = run.wall_seconds;
    const std::vector<json> recs = examples::parseRecords(lines);
    std::ostringstream cmd;
    cmd << "domo_tip_wiggle_experiment --reps " << reps << " --seed " << seed;
    writeReport(recs, cmd.str(), wall, out);
    std::printf("%zu trials; report in %s\n", recs.size(), out.file("tip_wiggle.md").c_str());
    return 0;
  });
}
