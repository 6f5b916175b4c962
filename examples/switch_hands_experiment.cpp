// domo_switch_hands_experiment: the SwitchHands experiment of thesis §10.1.1 (Fig. 10-3) on the simulated
// Domo. The hose, bent by 60° and held in four orientations (A-D, its second segment turned about the
// grasped one by 0°, 90°, 180°, 270°) or straight (E), is passed from the right hand to the left by
// SwitchHands with the tip estimated from the wiggle's rendered frames, and by the open-loop controller:
// the same skill given the fixed tip of a straight hose at the nominal grasp (the thesis's "ideal fixed
// tip location of a cylinder"). Also, with visual tip estimation only, the thesis's other objects: a
// bottle, a paint brush and the mixing spoon. Each trial draws its own realistic calibration error and a
// grasp varied by ±10° about the palm normal and ±10 mm along the axis. A trial succeeds, as in the
// thesis, if the object is not dropped; the report counts the transfers too (see its text). Writes switch_hands.md,
// switch_hands.png and switch_hands.jsonl into the report folder (docs/experiments by default).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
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
#include "support/records.hpp"
#include "support/switch_hands_rig.hpp"
#include "support/text.hpp"
#include "support/trials.hpp"

using namespace domo;
using json = nlohmann::json;

namespace {

/// A row of the report: an object of switchHandsObjects() and the thesis's result for it.
struct Condition {
  const char* name;    // the row ("A".."E" for the hose poses)
  const char* object;  // switchHandsObjects() name
  bool open_loop_too;  // also run with the open-loop controller (the hose poses)
  const char* thesis;  // "SwitchHands · open loop" successes in the thesis (Fig. 10-3), "" if none
};

// Fig. 10-3: SwitchHands 3/3, 3/3, 2/3, 3/3, 3/3 and open loop 0/3, 0/3, 1/3, 0/3, 2/3 for A-E.
constexpr Condition kConditions[] = {
    {"A", "hose_A", true, "3/3 · 0/3"},        {"B", "hose_B", true, "3/3 · 0/3"},
    {"C", "hose_C", true, "2/3 · 1/3"},        {"D", "hose_D", true, "3/3 · 0/3"},
    {"E", "hose_E", true, "3/3 · 2/3"},        {"bottle", "bottle", false, ""},
    {"paint brush", "paint_brush", false, ""}, {"mixing spoon", "mixing_spoon", false, ""},
};

struct Spec {
  std::size_t trial = 0;
  const Condition* condition = nullptr;
  bool open_loop = false;
  int rep = 0;
  std::uint64_t seed = 0;
};

std::vector<Spec> plan(int reps, std::uint64_t seed) {
  std::vector<Spec> specs;
  for (const Condition& c : kConditions)
    for (int loop = 0; loop < (c.open_loop_too ? 2 : 1); ++loop)
      for (int r = 0; r < reps; ++r) {
        Spec s;
        s.trial = specs.size();
        s.condition = &c;
        s.open_loop = loop == 1;
        s.rep = r;
        s.seed = seed + 7919 * std::uint64_t(r) + 104729 * std::uint64_t(&c - kConditions);  // same grasp for both
        specs.push_back(s);
      }
  return specs;
}

cv::Mat eyePicture(const examples::SwitchHandsRig& t) {
  cv::Mat img = t.rig.perception->frame().image.clone();
  if (img.empty()) return img;
  cv::resize(img, img, cv::Size(320, 240));
  return img;
}

double g_grip_from_tip = skills::SwitchHandsParams{}.grip_from_tip;  // --grip-from-tip

json runTrial(const Spec& spec, const Vec3& open_loop_tip, std::mutex& picture_mutex,
              std::map<std::string, cv::Mat>& pictures) {
  const Condition& c = *spec.condition;
  Rng rng(spec.seed);
  const double tilt = rng.uniform(-10.0, 10.0) * M_PI / 180.0;
  const double shift_error = rng.uniform(-0.01, 0.01);
  const examples::SwitchHandsObject& object = examples::switchHandsObject(c.object);
  examples::SwitchHandsSetup setup;
  setup.tool = examples::switchHandsToolSetup(object, spec.seed, tilt, shift_error);
  setup.fixed_tip = spec.open_loop;
  setup.params.grip_from_tip = g_grip_from_tip;
  examples::SwitchHandsRig t(setup);
  t.detectPalm();  // PalmServo on its own PalmDetector's sightings (§9.6.1), as domo_switch_hands
  json r = {{"trial", spec.trial},
            {"condition", c.name},
            {"object", c.object},
            {"controller", spec.open_loop ? "open_loop" : "visual"},
            {"rep", spec.rep},
            {"seed", spec.seed},
            {"tilt_deg", tilt * 180.0 / M_PI},
            {"shift_mm", 1000 * setup.tool.shift}};
  const Vec3 truth = t.rig.trueTipH();
  r["true_tip_mm"] = {1000 * truth.x(), 1000 * truth.y(), 1000 * truth.z()};
  Vec3 used = open_loop_tip;
  if (spec.open_loop) {
    t.fixed_tip->tip.tip_H = Stamped<Vec3>{0.0, Status::ok, open_loop_tip};
    t.runUntil(1.0, [] { return false; });  // GraspDetect signals the fixture's grasp
  } else {
    const double t0 = t.rig.robot.time();
    const bool found = t.estimateTip();
    r["wiggle_s"] = t.rig.robot.time() - t0;
    r["tip_found"] = found;
    if (!found) {
      r["outcome"] = "no_tip";
      const examples::SwitchHandsScore s = t.score();
      r["in_left"] = s.in_left;
      r["in_right"] = s.in_right;
      r["not_dropped"] = !s.dropped();
      return r;
    }
    used = t.rig.estimate->latest().tip_H.value;
  }
  r["tip_mm"] = {1000 * used.x(), 1000 * used.y(), 1000 * used.z()};
  r["tip_error_mm"] = 1000 * (used - truth).norm();
  const double start = t.rig.process->now();
  bool pictured = false;
  t.after_cycle = [&] {
    if (pictured || t.sw->stage() != slate::Stage::detect) return;
    pictured = true;  // the receiving palm servoed above the object: both hands in view
    if (spec.rep != 0) return;
    const std::lock_guard<std::mutex> lock(picture_mutex);
    pictures[std::string(c.name) + (spec.open_loop ? "/open_loop" : "/visual")] = eyePicture(t);
  };
  {
    const examples::SwitchHandsScore s = t.score();  // scoring: where the object is before the skill
    r["in_right_before"] = s.in_right;
    r["grasp_right_before"] = t.right_grasp->value().grasped;
  }
  r["started"] = t.request(5.0);
  t.runToOutcome(60.0);
  r["outcome"] = skills::toString(t.sw->outcome());
  r["stage"] = std::string(slate::toString(t.sw->stage()));
  r["attempts"] = t.sw->attempts();
  r["duration_s"] = t.rig.process->now() - start;
  r["contact"] = t.sw->contactTime() > start;
  t.after_cycle = nullptr;
  t.runUntil(8.0, [] { return false; });  // both arms retract; then the new grasp must hold on its own
  const examples::SwitchHandsScore s = t.score();
  r["in_left"] = s.in_left;
  r["in_right"] = s.in_right;
  r["not_dropped"] = !s.dropped();
  r["transferred"] = s.transferred();
  return r;
}

struct Tally {
  int trials = 0, not_dropped = 0, transferred = 0;
  std::vector<double> tip_error, duration;
};

std::string fraction(int a, int n) { return std::to_string(a) + "/" + std::to_string(n); }
double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
std::string num(double v, int digits = 1) { return v < 0 ? "—" : examples::fixed(v, digits); }

cv::Mat figure(const std::map<std::string, cv::Mat>& pictures, const std::map<std::string, Tally>& tally) {
  std::vector<std::vector<cv::Mat>> rows;
  for (const char* loop : {"visual", "open_loop"}) {
    std::vector<cv::Mat> row;
    for (const Condition& c : kConditions) {
      if (!c.open_loop_too) continue;
      const std::string key = std::string(c.name) + "/" + loop;
      const auto it = pictures.find(key);
      cv::Mat p = it != pictures.end() && !it->second.empty() ? it->second.clone()
                                                              : cv::Mat(240, 320, CV_8UC3, cv::Scalar(60, 60, 60));
      const auto tt = tally.find(key);
      const std::string label = std::string(c.name) +
                                (std::string(loop) == "visual" ? " SwitchHands " : " open loop ") +
                                (tt != tally.end() ? fraction(tt->second.transferred, tt->second.trials) : "-");
      examples::outlinedText(p, label, cv::Point(6, 230), 0.5, 3);
      row.push_back(p);
    }
    rows.push_back(row);
  }
  return examples::tile(rows);
}

void writeReport(const std::vector<json>& recs, const std::string& command, double wall, const examples::OutputDir& out,
                 bool figure_made) {
  std::map<std::string, Tally> tally;
  std::map<std::string, int> outcomes;
  for (const json& r : recs) {
    Tally& t = tally[r.at("condition").get<std::string>() + "/" + r.at("controller").get<std::string>()];
    ++t.trials;
    t.not_dropped += r.at("not_dropped").get<bool>() ? 1 : 0;
    t.transferred += r.value("transferred", false) ? 1 : 0;
    if (r.contains("tip_error_mm")) t.tip_error.push_back(r.at("tip_error_mm"));
    if (r.contains("duration_s") && r.value("transferred", false)) t.duration.push_back(r.at("duration_s"));
    ++outcomes[r.at("controller").get<std::string>() + ": " + r.at("outcome").get<std::string>()];
  }
  std::ostringstream md;
  md << "# SwitchHands against the open-loop controller (thesis §10.1.1, Fig. 10-3)\n\n"
     << "Generated by `" << command << "` from " << recs.size()
     << " trial records (`switch_hands.jsonl`, one JSON line per trial; `--from` remakes this page from them)"
     << (wall > 0 ? ", in " + examples::fixed(wall / 60.0, 1) + " min wall" : std::string()) << ".\n\n"
     << "## What is simulated, and how\n\n"
     << "The object is put into the right hand by a test fixture (the simulator lays it across the palm and the "
        "fingers close on it); each trial varies the grasp by up to ±10° about the palm normal and ±10 mm along "
        "the axis and draws its own realistic calibration error (1° per head joint, 5 mm / 1° per eye mount, 2 % "
        "focal length). The hose is two 150 mm segments of Ø 25 mm; A-D bend the second by 60°, turned about the "
        "grasped segment by 0°, 90°, 180° and 270°; E is straight. **SwitchHands** first wiggles the object in "
        "front of the right eye (WristWiggle) and takes x̂_t from TipEstimate on the rendered frames, then runs "
        "the skill (docs/two-hands.md): both arms to canonical poses planned from x̂_t, PalmServo on its own "
        "PalmDetector's sightings and WatchHand, "
        "the holder's stiffness lowered, CompliantLower until ContactDetect on the holder, PowerGrasp, the "
        "holder's release. The **open-loop** controller is the same skill given a fixed x̂_t: the straight "
        "hose's tip at the nominal grasp, measured once with perfect calibration (the thesis's \"ideal fixed tip "
        "location of a cylinder\"). The thesis counts a trial a success \"if the object was not dropped\"; its "
        "failures were drops (fingers dislodging the object). Here a miss often leaves the object in the right "
        "hand after the skill's three attempts, which is not dropped but not passed either, so both are counted, "
        "8 s after the skill's outcome (the simulator's truth scores it; nothing of it reaches the skill): "
        "**transferred** — in the left hand only, the hand-over the thesis's trials completed; **not dropped** "
        "— in either hand.\n\n"
     << "| pose / object | SwitchHands: transferred | not dropped | x̂_t error (mm), median | time to transfer (s), "
        "median | open loop: transferred | not dropped | thesis (SwitchHands · open loop) |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  int v_ok = 0, v_nd = 0, v_n = 0, o_ok = 0, o_nd = 0, o_n = 0;
  for (const Condition& c : kConditions) {
    const Tally& v = tally[std::string(c.name) + "/visual"];
    const Tally& o = tally[std::string(c.name) + "/open_loop"];
    if (v.trials == 0 && o.trials == 0) continue;
    md << "| " << c.name << " | " << fraction(v.transferred, v.trials) << " | " << fraction(v.not_dropped, v.trials)
       << " | " << num(median(v.tip_error)) << " | " << num(median(v.duration)) << " | "
       << (c.open_loop_too ? fraction(o.transferred, o.trials) : "—") << " | "
       << (c.open_loop_too ? fraction(o.not_dropped, o.trials) : "—") << " | " << (*c.thesis ? c.thesis : "—")
       << " |\n";
    if (c.open_loop_too) {
      v_ok += v.transferred;
      v_nd += v.not_dropped;
      v_n += v.trials;
      o_ok += o.transferred;
      o_nd += o.not_dropped;
      o_n += o.trials;
    }
  }
  md << "\nThe hose, all five poses: SwitchHands transferred " << fraction(v_ok, v_n) << " (not dropped "
     << fraction(v_nd, v_n) << "), the open-loop controller " << fraction(o_ok, o_n) << " (not dropped "
     << fraction(o_nd, o_n) << "); the thesis: 14/15 and 3/15 not dropped.\n\nOutcomes reported by the skill:";
  for (const auto& [k, n] : outcomes) md << " " << k << " " << n << ";";
  md << "\n\n";
  if (figure_made)
    md << "![The first trial of each hose pose](switch_hands.png)\n\n"
       << "The right eye's frame of the first trial of each hose pose when the receiving palm has been servoed "
          "above the object (top: SwitchHands, bottom: open loop), labelled with the pose's transferred count; grey: "
          "that trial never got so far (no plan, or the holder's or PalmServo's move timed out).\n";
  out.writeText("switch_hands.md", md.str());
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 3;
  std::uint64_t seed = 31;
  std::string report = DOMO_SOURCE_DATA_DIR "/../docs/experiments";
  std::string only;
  examples::TrialOptions trials;
  trials.jobs = 2;
  CLI::App app{
      "SwitchHands against the open-loop controller on the simulated Domo (thesis §10.1.1, Fig. 10-3): writes "
      "switch_hands.md, switch_hands.png and switch_hands.jsonl into the report folder.",
      "domo_switch_hands_experiment"};
  app.add_option("--reps", reps, "trials per pose and controller")
      ->check(examples::wholeWithin(1, 50))
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the grasps and calibration errors")->capture_default_str();
  app.add_option("--report", report, "report folder")->capture_default_str();
  app.add_option("--grip-from-tip", g_grip_from_tip,
                 "SwitchHands' grip_from_tip: the receiving palm this far back from x̂_t, m")
      ->check(CLI::Range(0.02, 0.2))
      ->capture_default_str();
  app.add_option("--only", only, "run only the conditions whose name contains this (e.g. \"A\" or \"bottle\")");
  examples::addTrialOptions(app, trials);
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_switch_hands_experiment", [&] {
    const examples::OutputDir out(report);
    std::mutex picture_mutex;
    std::map<std::string, cv::Mat> pictures;
    std::vector<Spec> specs;
    for (const Spec& s : plan(reps, seed))
      if (only.empty() || std::string(s.condition->name).find(only) != std::string::npos) specs.push_back(s);
    if (specs.empty()) throw std::invalid_argument("--only \"" + only + "\" matches no condition");
    const Vec3 open_loop_tip = trials.from.empty() ? examples::openLoopTip() : Vec3::Zero();  // a rig: only to run
    const examples::TrialRun run =
        examples::runOrReadTrials(trials, specs.size(), out.file("switch_hands.jsonl").string(), [&](std::size_t k) {
          const json r = runTrial(specs[k], open_loop_tip, picture_mutex, pictures);
          std::fprintf(stderr, "trial %zu: %s %s %d: %s, %s\n", k, specs[k].condition->name,
                       specs[k].open_loop ? "open loop" : "SwitchHands", specs[k].rep,
                       r.at("outcome").get<std::string>().c_str(),
                       r.at("not_dropped").get<bool>() ? "not dropped" : "dropped");
          return r.dump();
        });
    const std::vector<std::string>& lines = run.lines;
    const double wall = run.wall_seconds;
    const std::vector<json> recs = examples::parseRecords(lines);
    std::map<std::string, Tally> tally;
    for (const json& r : recs) {
      Tally& t = tally[r.at("condition").get<std::string>() + "/" + r.at("controller").get<std::string>()];
      ++t.trials;
      t.transferred += r.value("transferred", false) ? 1 : 0;
    }
    if (!pictures.empty()) examples::writeImage(out.file("switch_hands.png"), figure(pictures, tally));
    const bool figure_made = std::filesystem::exists(out.file("switch_hands.png"));
    std::ostringstream cmd;
    cmd << "domo_switch_hands_experiment --reps " << reps << " --seed " << seed << " --grip-from-tip "
        << examples::fixed(g_grip_from_tip, 3);
    if (!only.empty()) cmd << " --only \"" << only << "\"";
    writeReport(recs, cmd.str(), wall, out, figure_made);
    std::printf("%zu trials; report in %s\n", recs.size(), out.file("switch_hands.md").c_str());
    return 0;
  });
}
