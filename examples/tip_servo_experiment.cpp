// domo_tip_servo_experiment: Fig. 9-9 on the simulated Domo (thesis §9.2.3). The mixing spoon is put into
// the right hand by a fixture with seeded grasp variation and held rigidly; TipEstimate finds x̂_t from a
// rendered wiggle (no truth); then TipPose traces the projection of x̂_t around a 100-pixel square of the
// 320 × 240 right-eye image at 350 mm from the camera, and TipServo — after x̂_t has been servoed to the
// start point and the wrist wiggled for 5 s to initialise y_t — traces the same square with y_t updated
// online from TipPerception's detections and TipTracker's tracked block on the rendered frames. The true
// tip's pixel (the simulator's feature point through the true camera; the thesis used a colour fiducial)
// scores both. Writes docs/experiments/tip_servo.md, tip_servo.png and tip_servo.jsonl; the report is made
// from the records (--from remakes it).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "domo/core/random.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/text.hpp"
#include "support/tip_servo_trace.hpp"
#include "support/records.hpp"
#include "support/trials.hpp"

using namespace domo;
using json = nlohmann::json;

namespace {

struct Spec {
  std::size_t trial = 0;
  std::uint64_t seed = 0;
};

json samplesJson(const std::vector<examples::TraceSample>& s) {
  json a = json::array();
  for (const examples::TraceSample& x : s)
    a.push_back({std::lround(10 * x.desired.x()) / 10.0, std::lround(10 * x.desired.y()) / 10.0,
                 std::lround(10 * x.true_px.x()) / 10.0, std::lround(10 * x.true_px.y()) / 10.0,
                 std::lround(10 * x.controlled_px.x()) / 10.0, std::lround(10 * x.controlled_px.y()) / 10.0,
                 x.online ? 1 : 0});
  return a;
}

json lapJson(const examples::TraceResult& r) {
  std::vector<double> e;
  int online = 0;
  for (const examples::TraceSample& x : r.samples) {
    e.push_back(x.square_error);
    online += x.online;
  }
  json j = {{"square_error_px", e},
            {"start_error_px", r.start_square_error},
            {"online_fraction", r.samples.empty() ? 0.0 : double(online) / double(r.samples.size())},
            {"sightings_used", r.status.sightings_used},
            {"sightings_rejected", r.status.sightings_rejected},
            {"in_hand", r.in_hand},
            {"samples", samplesJson(r.samples)}};
  return j;
}

json runTrial(const Spec& spec) {
  examples::TipServoTraceSetup setup;
  Rng rng(spec.seed);
  // The grasp (ToolWiggleSetup's variation, as domo_tip_wiggle_experiment draws it for the spoon): turned
  // by up to ±20° about the palm normal and shifted by up to ±20 mm along the handle from its nominal grip.
  setup.wiggle.kind = "mixing_spoon";
  setup.wiggle.shift = 0.08 + rng.uniform(-0.02, 0.02);
  setup.wiggle.tilt = rng.uniform(-20.0, 20.0) * M_PI / 180.0;
  setup.wiggle.calibration_seed = spec.seed;
  setup.wiggle.wiggle.seed = spec.seed;
  examples::TipServoRig rig(setup);
  json r = {{"trial", spec.trial},
            {"seed", spec.seed},
            {"shift_mm", 1000 * setup.wiggle.shift},
            {"tilt_deg", setup.wiggle.tilt * 180 / M_PI}};
  const bool ok = rig.estimate();
  const skills::ObjectTip& tip = rig.rig().estimate->latest();
  r["estimate_status"] = std::string(toString(tip.tip_H.status));
  const Vec3 truth = rig.rig().trueTipH();
  r["true_tip_mm"] = {1000 * truth.x(), 1000 * truth.y(), 1000 * truth.z()};
  if (!ok) return r;
  r["x_hat_mm"] = {1000 * tip.tip_H.value.x(), 1000 * tip.tip_H.value.y(), 1000 * tip.tip_H.value.z()};
  r["x_hat_error_mm"] = 1000 * (tip.tip_H.value - truth).norm();
  json corners = json::array();
  for (const Vec2& c : rig.corners()) corners.push_back({c.x(), c.y()});
  r["corners_px"] = corners;
  const examples::TraceResult pose = rig.tracePose();
  const examples::TraceResult servo = rig.traceServo();
  r["tippose"] = lapJson(pose);
  r["tipservo"] = lapJson(servo);
  // How far x̂_t's projection is from the true tip at TipPose's start corner: the image error that
  // TipServo's gate (p(d | x̂_t, c) > ε, about 15 px) must bridge.
  r["x_hat_image_error_px"] =
      pose.samples.empty() ? -1.0 : (pose.samples[0].controlled_px - pose.samples[0].true_px).norm();
  r["tracker"] = {{"frames", servo.tracker.frames},
                  {"detections", servo.tracker.detections},
                  {"reinitialised", servo.tracker.reinitialised},
                  {"tracked", servo.tracker.tracked},
                  {"lost", servo.tracker.lost},
                  {"drifted", servo.tracker.drifted},
                  {"frame_not_kept", servo.tracker.frame_not_kept}};
  r["gate"] = {{"detections", servo.gate_detections},
               {"near_tip", servo.gate_near_tip},
               {"admitted", servo.gate_admitted},
               {"admitted_near_tip", servo.gate_admitted_near_tip},
               {"near_px", servo.near_px}};
  return r;
}

std::vector<double> pooled(const std::vector<json>& recs, const char* module) {
  std::vector<double> v;
  for (const json& r : recs)
    if (r.contains(module))
      for (double e : r.at(module).at("square_error_px")) v.push_back(e);
  return v;
}
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * double(v.size())))];
}
double mean(const std::vector<double>& v) {
  if (v.empty()) return -1.0;
  double s = 0.0;
  for (double x : v) s += x;
  return s / double(v.size());
}
std::string num(double v, int digits = 1) { return v < 0 ? "—" : examples::fixed(v, digits); }

// --- the picture: the traced square (Fig. 9-9 left) and the error histograms (right) -----------------

cv::Mat tracePanel(const json& lap, const std::vector<json>& corners, const std::string& title) {
  const int s = 2;  // 320 × 240 drawn at 640 × 480
  cv::Mat img(240 * s, 320 * s, CV_8UC3, cv::Scalar(255, 255, 255));
  auto pt = [&](double u, double v) { return cv::Point(int(std::lround(u * s)), int(std::lround(v * s))); };
  for (std::size_t c = 0; c < 4; ++c) {
    const json& a = corners[c];
    const json& b = corners[(c + 1) % 4];
    cv::line(img, pt(a[0], a[1]), pt(b[0], b[1]), cv::Scalar(255, 80, 0), 2, cv::LINE_AA);  // desired: blue
  }
  const json& smp = lap.at("samples");
  for (std::size_t i = 1; i < smp.size(); ++i) {
    cv::line(img, pt(smp[i - 1][4], smp[i - 1][5]), pt(smp[i][4], smp[i][5]), cv::Scalar(0, 0, 230), 1,
             cv::LINE_AA);  // the controlled tip (x̂_t or y_t) through the robot's model: red
    cv::line(img, pt(smp[i - 1][2], smp[i - 1][3]), pt(smp[i][2], smp[i][3]), cv::Scalar(0, 0, 0), 2,
             cv::LINE_AA);  // the true tip: black
  }
  cv::rectangle(img, cv::Point(0, 0), cv::Point(img.cols - 1, img.rows - 1), cv::Scalar(120, 120, 120), 1);
  examples::outlinedText(img, title, cv::Point(10, 28), 0.7);
  return img;
}

cv::Mat histogramPanel(const std::vector<double>& e, const std::string& title, double max_px) {
  const int w = 640, h = 480, bins = 30;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<int> count(bins, 0);
  for (double x : e) count[std::min(bins - 1, static_cast<int>(x / max_px * bins))]++;
  const int top = *std::max_element(count.begin(), count.end());
  const int x0 = 50, y0 = h - 50, pw = w - 80, ph = h - 110;
  for (int b = 0; b < bins; ++b) {
    const int bh = top > 0 ? int(double(count[b]) / top * ph) : 0;
    cv::rectangle(img, cv::Point(x0 + b * pw / bins, y0 - bh), cv::Point(x0 + (b + 1) * pw / bins - 2, y0),
                  cv::Scalar(60, 60, 60), cv::FILLED);
  }
  cv::line(img, cv::Point(x0, y0), cv::Point(x0 + pw, y0), cv::Scalar(0, 0, 0), 1);
  for (int k = 0; k <= 5; ++k) {
    const int x = x0 + k * pw / 5;
    cv::putText(img, examples::fixed(k * max_px / 5, 0), cv::Point(x - 10, y0 + 22), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(img, "pixel error from the square (all frames, all trials)", cv::Point(x0, h - 8),
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  examples::outlinedText(img, title, cv::Point(10, 28), 0.7);
  return img;
}

void writePicture(const std::vector<json>& recs, const examples::OutputDir& out) {
  const json* first = nullptr;
  for (const json& r : recs)
    if (r.contains("tipservo")) {
      first = &r;
      break;
    }
  if (first == nullptr) return;
  const std::vector<json> corners = first->at("corners_px");
  const std::vector<double> ep = pooled(recs, "tippose"), es = pooled(recs, "tipservo");
  const double max_px = std::max(10.0, std::ceil(std::max(quantile(ep, 0.99), quantile(es, 0.99)) / 10.0) * 10.0);
  const std::string t = " (trial " + std::to_string(first->at("trial").get<int>()) + ")";
  examples::writeImage(
      out.file("tip_servo.png"),
      examples::tile(
          {{tracePanel(first->at("tippose"), corners, "TipPose" + t), histogramPanel(ep, "TipPose", max_px)},
           {tracePanel(first->at("tipservo"), corners, "TipServo" + t), histogramPanel(es, "TipServo", max_px)}}));
}

// --- the report -------------------------------------------------------------------------------------------

void writeReport(const std::vector<json>& recs, const std::string& command, double wall,
                 const examples::OutputDir& out) {
  std::vector<const json*> done;
  for (const json& r : recs)
    if (r.contains("tipservo")) done.push_back(&r);
  std::ostringstream md;
  md << "# TipPose and TipServo tracing a 100-pixel square (thesis §9.2.3, Fig. 9-9)\n\n"
     << "Generated by `" << command << "` from " << recs.size()
     << " trial records (`tip_servo.jsonl`, one JSON line per trial; `--from` remakes this page from them)"
     << (wall > 0 ? ", in " + examples::fixed(wall / 60.0, 1) + " min wall" : std::string()) << ".\n\n"
     << "## What is simulated, and how\n\n"
     << "The mixing spoon is put into the right hand by a test fixture (laid across the palm, the fingers closed "
        "on it) with seeded grasp variation — turned by up to ±20° about the palm normal, shifted by up to ±20 mm "
        "along the handle — and then welded to the palm where the grasp put it (§9.2.3: \"the robot rigidly "
        "grasped a long spoon\"). Every trial draws its own realistic calibration error (1° per head joint, "
        "5 mm / 1° per eye mount, 2 % focal length). x̂_t comes from TipEstimate on a rendered wiggle (the "
        "motion model's most salient moving edge in the 320×240 right-eye frames, c_i from the joint angles "
        "each frame carries, the MLE of Eq. 9.5); no truth enters it. Then, with the head held still:\n\n"
     << "- **TipPose**: x̂_t is brought to the square's top-left corner (5 s), then the target moves along the "
        "square clockwise in 5 px steps every 0.2 s (one 400 px lap in 16 s). The targets are "
        "`pixelDepthTarget(pixel, 350 mm)` through the eye pose of the measured head joints.\n"
     << "- **TipServo**: x̂_t is brought to the same corner (5 s); the wrist is wiggled for 5 s (WristWiggle "
        "with x̂_t as its x_q: ±30°, at most 2 px of predicted tip motion per frame) \"to create an initial "
        "estimate of y_t\"; the tip is brought back to the corner (5 s) and the same lap is traced. Throughout, "
        "a TipPerception collecting continuously gives the fresh detections, TipServo gates them with "
        "p(d | x̂_t, c) > ε (Eq. 9.1) and tells TipTracker, which (re)starts a 4×4 block tracker at the "
        "detection in the detection's frame and tracks it in the following frames; detections and tracked "
        "pixels update y_t, which TipServo controls in place of x̂_t while it is younger than 1 s.\n\n"
     << "The score is the true tip's pixel (the simulator's feature point of the spoon through the true camera; "
        "the thesis used a colour fiducial) in every eye frame of the lap, as its distance from the square's "
        "outline. Both modules servo the tip's position only (the direction spring that would keep the spoon "
        "\"aligned with gravity\" is off: on the simulated arm it is too slow, docs/tip.md).\n\n";
  md << "## Results\n\n";
  const std::vector<double> ep = pooled(recs, "tippose"), es = pooled(recs, "tipservo");
  md << done.size() << " of " << recs.size() << " trials gave x̂_t and traced both laps; " << ep.size() << " and "
     << es.size() << " eye frames scored.\n\n"
     << "| module | mean (px) | median (px) | 95th percentile (px) |\n|---|---|---|---|\n"
     << "| TipPose | " << num(mean(ep)) << " | " << num(quantile(ep, 0.5)) << " | " << num(quantile(ep, 0.95)) << " |\n"
     << "| TipServo | " << num(mean(es)) << " | " << num(quantile(es, 0.5)) << " | " << num(quantile(es, 0.95))
     << " |\n\n";
  // What the controllers believed against the truth: the controlled tip's projection through the robot's
  // model (x̂_t for TipPose; y_t in TipServo's frames that used it) against the true tip's pixel.
  std::vector<double> belief_pose, belief_servo, xerr;
  for (const json* r : done) {
    xerr.push_back(r->at("x_hat_error_mm"));
    for (const json& x : r->at("tippose").at("samples"))
      belief_pose.push_back(
          std::hypot(x[4].get<double>() - x[2].get<double>(), x[5].get<double>() - x[3].get<double>()));
    for (const json& x : r->at("tipservo").at("samples"))
      if (x[6].get<int>() == 1)
        belief_servo.push_back(
            std::hypot(x[4].get<double>() - x[2].get<double>(), x[5].get<double>() - x[3].get<double>()));
  }
  md << "What each controller servoed against the truth — the controlled tip's projection through the robot's "
        "own model against the true tip's pixel, over the same frames: x̂_t (TipPose) "
     << num(mean(belief_pose)) << " px mean, median " << num(quantile(belief_pose, 0.5)) << " px; y_t (TipServo, the "
     << belief_servo.size() << " frames it used y_t) " << num(mean(belief_servo)) << " px mean, median "
     << num(quantile(belief_servo, 0.5))
     << " px. A y_t from the tip itself would be a few pixels from it (the "
        "calibration error between the model's and the true camera); one no nearer than x̂_t means the gate let "
        "through something else.\n\n";
  {
    int n = 0, near = 0, adm = 0, adm_near = 0;
    for (const json* r : done) {
      if (!r->contains("gate")) continue;
      const json& g = r->at("gate");
      n += g.at("detections").get<int>();
      near += g.at("near_tip").get<int>();
      adm += g.at("admitted").get<int>();
      adm_near += g.at("admitted_near_tip").get<int>();
    }
    if (n > 0)
      md << "The gate against the truth, over TipServo's whole runs (approach, wiggle, lap): of " << n
         << " fresh detections, " << near << " (" << num(100.0 * near / n, 0)
         << " %) were within 10 px of the true tip's pixel in their frame; the gate p(d | x̂_t, c) > ε admitted " << adm
         << ", of which " << adm_near << " (" << num(adm ? 100.0 * adm_near / adm : -1.0, 0)
         << " %) were near the tip; of the detections near the tip it admitted "
         << num(near ? 100.0 * adm_near / near : -1.0, 0) << " %.\n\n";
  }
  md << "Per trial (pixel errors: the lap's mean distance of the true tip from the square; **x̂_t image error**: "
        "x̂_t's projection against the true tip at TipPose's start corner, what the gate must bridge; **gate**: "
        "fresh detections and tracked pixels TipServo used / rejected; **online**: frames of the lap in which "
        "TipServo controlled y_t):\n\n"
     << "| trial | x̂_t error (mm) | x̂_t image error (px) | TipPose mean (px) | TipServo mean (px) | online | "
        "gate used / rejected | tracks started / drifted | tool in hand |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  int better = 0;
  for (const json* r : done) {
    const json& p = r->at("tippose");
    const json& s = r->at("tipservo");
    const double mp = mean(p.at("square_error_px").get<std::vector<double>>());
    const double ms = mean(s.at("square_error_px").get<std::vector<double>>());
    better += ms < mp;
    md << "| " << r->at("trial").get<int>() << " | " << num(r->at("x_hat_error_mm")) << " | "
       << num(r->at("x_hat_image_error_px")) << " | " << num(mp) << " | " << num(ms) << " | "
       << num(100 * s.at("online_fraction").get<double>(), 0) << " % | " << s.at("sightings_used").get<int>() << " / "
       << s.at("sightings_rejected").get<int>() << " | " << r->at("tracker").at("reinitialised").get<int>() << " / "
       << r->at("tracker").at("drifted").get<int>() << " | "
       << (p.at("in_hand").get<bool>() && s.at("in_hand").get<bool>() ? "yes" : "no") << " |\n";
  }
  for (const json& r : recs)
    if (!r.contains("tipservo"))
      md << "| " << r.at("trial").get<int>() << " | no x̂_t (" << r.at("estimate_status").get<std::string>()
         << ") | | | | | | | |\n";
  md << "\nTipServo's lap was better than TipPose's in " << better << " of " << done.size() << " trials.\n\n";
  // Trials whose x̂_t image error was within the gate against those beyond it.
  std::vector<double> within_p, within_s, beyond_p, beyond_s;
  for (const json* r : done) {
    const double mp = mean(r->at("tippose").at("square_error_px").get<std::vector<double>>());
    const double ms = mean(r->at("tipservo").at("square_error_px").get<std::vector<double>>());
    (r->at("x_hat_image_error_px").get<double>() <= 15.0 ? within_p : beyond_p).push_back(mp);
    (r->at("x_hat_image_error_px").get<double>() <= 15.0 ? within_s : beyond_s).push_back(ms);
  }
  md << "By x̂_t's image error at the start: within 15 px (about where Eq. 9.1's tip term falls to ε, 3 σ_t) "
     << within_p.size() << " trials, TipPose " << num(mean(within_p)) << " px and TipServo " << num(mean(within_s))
     << " px mean; beyond it " << beyond_p.size() << " trials, TipPose " << num(mean(beyond_p)) << " px and TipServo "
     << num(mean(beyond_s)) << " px.\n\n";
  if (mean(es) >= 0.9 * mean(ep)) {
    int n = 0, near = 0, adm = 0, adm_near = 0;
    for (const json* r : done) {
      if (!r->contains("gate")) continue;
      n += r->at("gate").at("detections").get<int>();
      near += r->at("gate").at("near_tip").get<int>();
      adm += r->at("gate").at("admitted").get<int>();
      adm_near += r->at("gate").at("admitted_near_tip").get<int>();
    }
    md << "**Why TipServo is not better here** (measured). x̂_t from the rendered wiggle is " << num(quantile(xerr, 0.5))
       << " mm (median) from the true tip; during TipPose's lap its projection is " << num(mean(belief_pose))
       << " px (mean) from the true tip's pixel, and during TipServo's lap y_t's is " << num(mean(belief_servo))
       << " px — y_t is no nearer the truth than x̂_t, so servoing it cannot do better. The fresh detections are "
          "rarely the tip: "
       << num(n ? 100.0 * near / n : -1.0, 0)
       << " % of them were within 10 px of it (the motion model's most salient moving edge is mostly somewhere else). "
          "The gate p(d | x̂_t, c) > ε (within about 15 px of "
          "x̂_t's projection, 3 σ_t of Eq. 9.1) admitted "
       << num(near ? 100.0 * adm_near / near : -1.0, 0)
       << " % of the tip's detections but also as many others: " << num(adm ? 100.0 * (adm - adm_near) / adm : -1.0, 0)
       << " % of the admitted detections were not the tip, because x̂_t's image error is itself about as large "
          "as the gate. Each admitted detection re-initialises the tracker there, so y_t — the point of the "
          "tracked ray nearest x̂_t — is taken from something other than the tip about as often as from it, "
          "and the re-initialisations add motion of their own (the 95th percentile). The thesis's result "
          "needs fresh detections that are the tip and an x̂_t whose image error is well inside the gate; "
          "with a perfect tracker stand-in the same controller traces the square's corners within 1.4 px "
          "against TipPose's 25.9 px (`TipSkillsSim.TipServoTracesThePixelSquareBetterThanTipPoseWithA2cmTipError`)."
          "\n\n";
  }
  md << "**The thesis** (Fig. 9-9, traces and histograms without printed values): \"As the results show, the "
        "visual feedback significantly reduced the feedforward controller error. Inspection of the results for "
        "the TipPose controller shows a horizontal error in the estimation of x̂_t. The TipServo controller "
        "compensates for this error.\"\n\n";
  md << "![Fig. 9-9 on the simulated Domo](tip_servo.png)\n\n"
     << "Left: the first trial's laps — the square (blue), the controlled tip (x̂_t for TipPose, y_t or x̂_t for "
        "TipServo) through the robot's own model (red), the true tip (black). Right: the histograms of the true "
        "tip's distance from the square over every frame of every trial (the last bin holds everything beyond).\n";
  out.writeText("tip_servo.md", md.str());
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 6;
  std::uint64_t seed = 21;
  std::string report = DOMO_SOURCE_DATA_DIR "/../docs/experiments";
  examples::TrialOptions trials;
  trials.jobs = 2;
  CLI::App app{
      "TipPose and TipServo tracing a 100-pixel square on the simulated Domo (thesis §9.2.3, Fig. 9-9): writes "
      "tip_servo.md, tip_servo.png and tip_servo.jsonl into the report folder.",
      "domo_tip_servo_experiment"};
  app.add_option("--reps", reps, "seeded trials (grasp and calibration)")
      ->check(examples::wholeWithin(1, 200))
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the grasps and calibration errors")->capture_default_str();
  app.add_option("--report", report, "report folder")->capture_default_str();
  examples::addTrialOptions(app, trials);
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_tip_servo_experiment", [&] {
    const examples::OutputDir out(report);
    std::vector<Spec> specs;
    for (int k = 0; k < reps; ++k) specs.push_back(Spec{std::size_t(k), seed + 7919 * std::uint64_t(k)});
    const examples::TrialRun run =
        examples::runOrReadTrials(trials, specs.size(), out.file("tip_servo.jsonl").string(), [&](std::size_t k) {
          const json r = runTrial(specs[k]);
          if (r.contains("tipservo")) {
            std::fprintf(stderr, "trial %zu: x̂_t %.1f mm, TipPose %.1f px, TipServo %.1f px\n", k,
                         r.at("x_hat_error_mm").get<double>(),
                         mean(r.at("tippose").at("square_error_px").get<std::vector<double>>()),
                         mean(r.at("tipservo").at("square_error_px").get<std::vector<double>>()));
          } else {
            std::fprintf(stderr, "trial %zu: no x̂_t\n", k);
          }
          return r.dump();
        });
    const std::vector<std::string>& lines = run.lines;
    const double wall = run.wall_seconds;
    const std::vector<json> recs = examples::parseRecords(lines);
    std::ostringstream cmd;
    cmd << "domo_tip_servo_experiment --reps " << reps << " --seed " << seed;
    writePicture(recs, out);
    writeReport(recs, cmd.str(), wall, out);
    std::printf("%zu trials; report in %s\n", recs.size(), out.file("tip_servo.md").c_str());
    return 0;
  });
}
