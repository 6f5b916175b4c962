// domo_surface_test_experiment: the SurfaceTest experiment of thesis §7.4.1 (Fig. 7-7) on the simulated
// Domo: "we tested SurfaceTest for 15 consecutive trials. For each trial the shelf was moved to an
// arbitrary location near the robot. The shelf height was varied between 50 mm and -150 mm relative to
// the shoulder. Some locations were deliberately out of reach of the robot, and some were too close in."
// Writes surface_test.md, surface_test.png (the hand's path in each trial, side view) and the per-trial
// records surface_test.jsonl into the report folder.
//
// Each trial is a fresh simulated robot with the shelf at a seeded random place (edge 0.40-0.85 m in front
// of the torso, 0.05-0.40 m to the right, top +50 to −150 mm from the shoulder, heading ±0.25 rad), the
// head looking straight ahead, the realistic calibration error, rendered 160 × 120 eyes; SurfaceTest is
// requested once. The robot decides from what it senses (ShelfDetect on the rendered right eye, the arm's
// joint angles and torques). Scored from the simulator's truth: whether the shelf could be reached (the
// arm's inverse kinematics puts the wrist 4 cm in front of the edge to 8 cm onto the board, 4-8 cm above
// it) and, where it was
// found, the height error and where the hand came to rest. A trial succeeds if a reachable shelf is found
// with the height within 2 cm and the hand resting on the board (from 5 cm in front of the edge to its
// back), or an unreachable one is reported out of reach.
//
//   domo_surface_test_experiment [--trials 15 | --quick] [--seed 74] [--require-all] [--jobs 2]
//                                [--shard i/n] [--records FILE] [--from FILE...] [--report docs/experiments]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/surface_skills.hpp"
#include "domo/slate/process.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/records.hpp"
#include "support/text.hpp"
#include "support/trials.hpp"

using namespace domo;
using json = nlohmann::json;

namespace {

struct TrialSpec {
  Vec3 edge = Vec3::Zero();  // the middle of the shelf's leading edge, top ({W})
  double yaw = 0.0;          // heading of the board's inward normal
  std::uint64_t seed = 1;
};

double shoulderHeight() {
  static const double z = [] {
    const body::RobotModel model = body::RobotModel::loadDefault();
    const kinematics::BodyKit kit(model);
    return kit.arm(body::Side::right).ik().shoulder().z();
  }();
  return z;
}

std::vector<TrialSpec> plan(int trials, std::uint64_t seed, bool quick) {
  if (quick) {  // the smoke test: a shelf in reach, one out of reach, one close in and high
    const double s = shoulderHeight();
    return {{Vec3(0.55, -0.20, s - 0.12), 0.0, seed * 1000},
            {Vec3(0.95, -0.25, s - 0.17), 0.0, seed * 1000 + 1},
            {Vec3(0.50, -0.19, s + 0.04), 0.0, seed * 1000 + 2}};
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(0.40, 0.85), y(-0.40, -0.05), dz(-0.15, 0.05), yaw(-0.25, 0.25);
  std::vector<TrialSpec> out;
  for (int k = 0; k < trials; ++k) {
    TrialSpec t;
    t.edge = Vec3(x(rng), y(rng), 0.0);
    t.edge.z() = shoulderHeight() + dz(rng);  // "between 50 mm and -150 mm relative to the shoulder"
    t.yaw = yaw(rng);
    t.seed = seed * 1000 + std::uint64_t(k);
    out.push_back(t);
  }
  return out;
}

sim::Scenario scenario(const TrialSpec& t) {
  sim::Scenario s = sim::emptyScenario();
  s.name = "surface_test_experiment";
  s.seed = t.seed;
  s.table.enabled = true;
  s.shelf.enabled = true;
  s.shelf.position = t.edge;
  s.shelf.yaw = t.yaw;
  s.background.clutter = true;
  s.background.seed = 5;
  sim::validate(s);
  return s;
}

Vec3 inward(double yaw) { return Vec3(std::cos(yaw), std::sin(yaw), 0.0); }

// Scoring from the truth: can the arm put its hand on the front of the board? The wrist ({H}'s origin) at
// any of 4 × 3 × 2 points from 4 cm in front of the edge (the fingers then lie on the board) to 8 cm onto it,
// ±10 cm along the edge, 4-8 cm above it, with the canonical swivel angle.
bool reachable(const kinematics::ArmKit& arm, const TrialSpec& t) {
  const Vec3 in = inward(t.yaw), along = Vec3::UnitZ().cross(in);
  for (double d : {-0.04, 0.0, 0.04, 0.08}) {
    for (double a : {-0.10, 0.0, 0.10}) {
      for (double up : {0.04, 0.08}) {
        const Vec3 x = t.edge + d * in + a * along + Vec3(0.0, 0.0, up);
        const kinematics::CanonicalMatch m = arm.postures().nearest(x);
        if (!m.ok()) continue;
        const kinematics::IkSolution s =
            arm.ik().solveWithinLimits(x, m.phi, Vec2::Zero(), arm.postures().postures()[std::size_t(m.index)].q);
        if (s.reachable() && s.withinLimits()) return true;
      }
    }
  }
  return false;
}

json runTrial(const TrialSpec& spec) {
  const sim::Scenario sc = scenario(spec);
  sim::SimParams sp;
  sp.image_width = 160;
  sp.image_height = 120;
  sp.camera_rate_hz = 15.0;
  sp.calibration = sim::CalibrationError::realistic();
  sp.calibration.seed = spec.seed;
  sim::SimRobot robot(sc, sp);
  const kinematics::BodyKit kit(robot.robotModel());
  SteppedClock clock;
  clock.attach(robot);
  slate::ProcessParams pp;
  pp.trace_capacity = 0;
  slate::Process process(clock, pp);
  robot::RobotBridge bridge(process, robot);
  skills::LatestValue<skills::ShelfPercept> percepts;
  skills::SurfaceSkills s = skills::SurfaceSkills::declare(process, bridge, kit, percepts);
  auto& request = process.add<skills::TaskRequest>("TestRequest", *s.task, *s.surface_test);
  skills::ShelfDetector detector;
  skills::ShelfPerceptionRunner runner(robot, detector, percepts);
  process.start();
  const kinematics::ArmKit& arm = kit.arm(body::Side::right);
  const bool expect_reach = reachable(arm, spec);
  json rec = {{"seed", spec.seed},         {"edge", {spec.edge.x(), spec.edge.y(), spec.edge.z()}},
              {"yaw", spec.yaw},           {"height_rel_shoulder_mm", 1000.0 * (spec.edge.z() - shoulderHeight())},
              {"reachable", expect_reach}, {"too_close", spec.edge.x() < 0.5}};
  request.set(true);
  json path = json::array();
  const skills::SurfaceTest& test = *s.surface_test;
  double t_seen = -1.0;
  for (int i = 0; i < 4500 && test.successes() + test.failures() == 0; ++i) {
    process.runCycles(1);
    runner.poll();
    if (t_seen < 0.0 && s.shelf_detect->output().value().present()) t_seen = process.now();
    if (i % 20 == 0) {  // the hand's path at 5 Hz (forward kinematics of the measured arm)
      const Vec3 h = arm.arm().handPose(skills::measuredArm(bridge, body::Side::right)).translation();
      path.push_back(json::array({h.x(), h.y(), h.z()}));
    }
  }
  const skills::SurfaceModel& m = test.model();
  rec["finished"] = test.successes() + test.failures() > 0;
  rec["outcome"] = skills::toString(m.outcome);
  rec["time_s"] = process.now();
  rec["first_seen_s"] = t_seen;
  rec["premature_contact"] = m.premature_contact;
  rec["reapproaches"] = m.reapproaches;
  rec["reach_depth"] = m.reach_depth;
  rec["edge_seen"] = {m.edge_mid_W.x(), m.edge_mid_W.y(), m.edge_mid_W.z()};
  rec["edge_seen_error_mm"] = 1000.0 * (m.edge_mid_W - spec.edge).norm();
  rec["path"] = path;
  bool on_board = false;
  if (m.outcome == skills::SurfaceOutcome::found && m.height.ok()) {
    const Vec3 d = m.hand_contact_W - spec.edge;
    const double along = d.dot(inward(spec.yaw)), across = d.dot(Vec3::UnitZ().cross(inward(spec.yaw)));
    on_board = along > -0.05 && along < sc.shelf.depth && std::abs(across) < 0.5 * sc.shelf.width + 0.05;
    rec["height_m"] = m.height.value;
    rec["height_error_mm"] = 1000.0 * (m.height.value - spec.edge.z());
    rec["hand_contact"] = {m.hand_contact_W.x(), m.hand_contact_W.y(), m.hand_contact_W.z()};
    rec["hand_onto_board_m"] = along;
  }
  rec["on_board"] = on_board;
  const bool found_right = expect_reach && m.outcome == skills::SurfaceOutcome::found && on_board &&
                           std::abs(m.height.value - spec.edge.z()) <= 0.02;
  const bool refused_right = !expect_reach && (m.outcome == skills::SurfaceOutcome::out_of_reach ||
                                               m.outcome == skills::SurfaceOutcome::unreachable);
  rec["success"] = found_right || refused_right;
  request.set(false);
  process.runCycles(100);
  rec["retract_owns_arm"] = bridge.owner(robot::Resource::right_arm) == s.retract->id();
  return rec;
}

// --- the report, from the records --------------------------------------------------------------------

std::string num(double v, int digits = 1) { return std::isfinite(v) ? examples::fixed(v, digits) : "—"; }

void drawFigure(const std::vector<json>& recs, const std::filesystem::path& file) {
  // Side view: distance in front of the torso (x) against height (z), one colour per trial.
  const int W = 760, H = 460;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect plot(60, 40, 660, 360);
  cv::rectangle(img, plot, cv::Scalar(0, 0, 0));
  const double x0 = 0.0, x1 = 1.1, z0 = -0.1, z1 = 0.6;
  auto P = [&](double x, double z) {
    return cv::Point(plot.x + int((x - x0) / (x1 - x0) * plot.width),
                     plot.y + plot.height - int((z - z0) / (z1 - z0) * plot.height));
  };
  for (double v = 0.0; v <= 1.01; v += 0.2)
    cv::putText(img, examples::fixed(v, 1), P(v, z0) + cv::Point(-10, 16), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0));
  for (double v = 0.0; v <= 0.61; v += 0.2)
    cv::putText(img, examples::fixed(v, 1), P(x0, v) + cv::Point(-34, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0));
  cv::line(img, P(x0, shoulderHeight()), P(x1, shoulderHeight()), cv::Scalar(200, 200, 200), 1);
  for (std::size_t k = 0; k < recs.size(); ++k) {
    const json& r = recs[k];
    const cv::Scalar c((37 * k) % 200, (91 * k + 60) % 200, (53 * k + 120) % 220);
    const double ex = r.at("edge")[0].get<double>(), ez = r.at("edge")[2].get<double>(),
                 yaw = r.at("yaw").get<double>();
    cv::line(img, P(ex, ez), P(ex + 0.3 * std::cos(yaw), ez), c, 3);  // the board (its depth along x)
    cv::Point prev(-1, -1);
    for (const json& p : r.at("path")) {
      const cv::Point pt = P(p[0].get<double>(), p[2].get<double>());
      if (prev.x >= 0) cv::line(img, prev, pt, c, 1);
      prev = pt;
    }
    if (prev.x >= 0) {
      cv::circle(img, prev, 4, c, r.at("success").get<bool>() ? cv::FILLED : 1);
      cv::putText(img, std::to_string(r.at("trial").get<int>()), prev + cv::Point(5, -5), cv::FONT_HERSHEY_SIMPLEX,
                  0.35, c);
    }
  }
  cv::putText(img, "SurfaceTest trials: the hand's path (x forward, z up, m); thick: the board; grey: shoulder",
              cv::Point(plot.x, 25), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0));
  cv::putText(img, "filled dot: trial succeeded, ring: failed", cv::Point(plot.x, H - 18), cv::FONT_HERSHEY_SIMPLEX,
              0.42, cv::Scalar(80, 80, 80));
  examples::writeImage(file, img);
}

void writeReport(const std::vector<json>& recs, const std::string& command, double wall,
                 const examples::OutputDir& out) {
  int n = 0, ok = 0, reach = 0, found = 0, refused = 0, unreach = 0, premature = 0, premature_ok = 0, close = 0,
      close_ok = 0;
  std::vector<double> errs;
  for (const json& r : recs) {
    ++n;
    const bool s = r.at("success").get<bool>();
    ok += s;
    if (r.at("reachable").get<bool>()) {
      ++reach;
      found += s;
    } else {
      ++unreach;
      refused += s;
    }
    if (r.at("premature_contact").get<bool>()) {
      ++premature;
      premature_ok += s;
    }
    if (r.at("too_close").get<bool>()) {
      ++close;
      close_ok += s;
    }
    if (r.contains("height_error_mm")) errs.push_back(std::abs(r.at("height_error_mm").get<double>()));
  }
  std::sort(errs.begin(), errs.end());
  drawFigure(recs, out.file("surface_test.png"));
  std::ofstream md = out.open("surface_test.md");
  md << "# SurfaceTest on the simulated Domo (thesis §7.4.1, Fig. 7-7)\n\n"
     << "Written by `" << command << "` (examples/surface_test_experiment.cpp) from " << n
     << " trial records (`surface_test.jsonl`, one JSON line per trial; `--from` remakes this page from them)"
     << (wall > 0 ? " in " + examples::fixed(wall, 0) + " s of wall time" : "") << ".\n\n"
     << "**Set-up.** Each trial is a fresh simulated Domo with the shelf (a 0.5 × 0.3 m board with two green "
        "stickers on its leading edge) at a seeded random place: the edge 0.40-0.85 m in front of the torso and "
        "0.05-0.40 m to the right, its top +50 to −150 mm from the shoulder (the thesis's range), its heading "
        "±0.25 rad. The head starts straight ahead; SurfaceTest is requested once and runs as in docs/surface.md "
        "(VisualSearch/ShelfDetect/VisualFixate on rendered 160 × 120 frames with the realistic calibration error, "
        "CameraReach along the ray, the retraction and re-approach after a premature contact, CompliantLower at "
        "Kps = 0). Scored from the simulator's truth: *reachable* means the arm's inverse kinematics puts the wrist at "
        "some point from 4 cm in front of the edge (the fingers on the board) to 8 cm onto it, within 10 cm of the "
        "edge's middle, 4-8 cm above it; a reachable shelf must be "
        "found with the height "
        "within 2 cm and the hand resting on the board (from 5 cm in front of the edge to its back), an unreachable "
        "one reported out of reach. *Too close*: the edge less than 0.5 m in front of the torso, where the fingers "
        "start under the board.\n\n"
     << "![hand paths](surface_test.png)\n\n"
     << "## Beside the thesis\n\n| | thesis (Domo, §7.4.1) | simulation |\n|---|---|---|\n"
     << "| consecutive trials succeeded | 15 of 15 | " << ok << " of " << n << " |\n"
     << "| reachable shelves found (height within 2 cm, hand on the board) | — | " << found << " of " << reach << " |\n"
     << "| unreachable shelves reported out of reach | trials C and E of Fig. 7-7 | " << refused << " of " << unreach
     << " |\n"
     << "| premature contact, then success | trial B of Fig. 7-7 | " << premature_ok << " of " << premature << " |\n"
     << "| shelves too close in (edge < 0.5 m) | \"the arm can get trapped under the shelf if it is too close\" | "
     << close_ok << " of " << close << " succeeded |\n"
     << "| height error of found shelves, median / max | — (the thesis keeps joint angles only) | "
     << (errs.empty() ? std::string("—") : num(errs[errs.size() / 2], 1) + " / " + num(errs.back(), 1) + " mm")
     << " |\n\n"
     << "## Trials\n\n| trial | edge (m) | top vs shoulder (mm) | reachable | outcome | premature / re-approaches | "
        "height error (mm) | hand onto board (m) | edge seen off (mm) | time (s) | success |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const json& r : recs) {
    const json& e = r.at("edge");
    md << "| " << r.at("trial").get<int>() << " | (" << num(e[0].get<double>(), 2) << ", " << num(e[1].get<double>(), 2)
       << ", " << num(e[2].get<double>(), 2) << ") | " << num(r.at("height_rel_shoulder_mm").get<double>(), 0) << " | "
       << (r.at("reachable").get<bool>() ? "yes" : "no") << (r.at("too_close").get<bool>() ? " (too close)" : "")
       << " | " << r.at("outcome").get<std::string>() << " | " << (r.at("premature_contact").get<bool>() ? "yes" : "no")
       << " / " << r.at("reapproaches").get<int>() << " | " << num(r.value("height_error_mm", NAN), 1) << " | "
       << num(r.value("hand_onto_board_m", NAN), 2) << " | " << num(r.at("edge_seen_error_mm").get<double>(), 0)
       << " | " << num(r.at("time_s").get<double>(), 1) << " | " << (r.at("success").get<bool>() ? "yes" : "**no**")
       << " |\n";
  }
  std::printf("%d of %d trials succeeded (%d of %d reachable found, %d of %d unreachable refused)\n", ok, n, found,
              reach, refused, unreach);
}

}  // namespace

int main(int argc, char** argv) {
  int trials_n = 15;
  std::uint64_t seed = 74;
  std::string report = DOMO_SOURCE_DATA_DIR "/../docs/experiments";
  bool require_all = false, quick = false;
  examples::TrialOptions trials;
  trials.jobs = 2;
  CLI::App app{
      "The SurfaceTest experiment of thesis §7.4.1 on the simulated Domo: the shelf at random places, some out "
      "of reach, some too close; writes surface_test.md, surface_test.png and surface_test.jsonl.",
      "domo_surface_test_experiment"};
  app.add_option("--trials", trials_n, "consecutive trials")
      ->check(examples::wholeWithin(1, 200))
      ->capture_default_str();
  examples::addSeed(app, seed, "the shelf places' seed");
  app.add_option("--report", report, "report folder")->capture_default_str();
  app.add_flag("--require-all", require_all, "exit 1 unless every trial succeeded");
  app.add_flag("--quick", quick, "three fixed shelf places (in reach, out of reach, close in) instead of --trials");
  examples::addTrialOptions(app, trials);
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_surface_test_experiment", [&] {
    const examples::OutputDir out(report);
    const std::vector<TrialSpec> specs = plan(trials_n, seed, quick);
    const examples::TrialRun run =
        examples::runOrReadTrials(trials, specs.size(), out.file("surface_test.jsonl").string(), [&](std::size_t k) {
          json r = runTrial(specs[k]);
          r["trial"] = k;
          std::fprintf(stderr, "trial %zu: edge (%.2f %.2f %.2f): %s, %s\n", k, specs[k].edge.x(), specs[k].edge.y(),
                       specs[k].edge.z(), r.at("outcome").get<std::string>().c_str(),
                       r.at("success").get<bool>() ? "success" : "FAILED");
          return r.dump();
        });
    const std::vector<std::string>& lines = run.lines;
    const double wall = run.wall_seconds;
    const std::vector<json> recs = examples::parseRecords(lines);
    std::ostringstream cmd;
    cmd << "domo_surface_test_experiment " << (quick ? std::string("--quick") : "--trials " + std::to_string(trials_n))
        << " --seed " << seed;
    writeReport(recs, cmd.str(), wall, out);
    if (require_all)
      for (const json& r : recs)
        if (!r.at("success").get<bool>()) return 1;
    return 0;
  });
}
