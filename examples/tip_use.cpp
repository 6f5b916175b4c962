// domo_tip_use: TipUse (thesis §9.5.4, Fig. 9-15) end to end on the simulated Domo — the robot finds the
// tip of a spoon it holds and stirs with it.
//
// A mixing spoon is put into Domo's right hand (a fixture: the simulator lays it across the palm and the
// fingers close on it). TipUse then works from the measured joints and the rendered eye frames only:
// GraspDetect's grasp makes it ready; PostureMove presents the spoon to the right eye while WatchHand turns
// the gaze to it; WristWiggle rotates the wrist while TipEstimate finds the fastest-moving point in the
// frames and the tip x̂_t by maximum likelihood; TipServo then moves x̂_t through the task's goals — here a
// stirring circle below where the tip was found (the task "stir a cup" of §10.5), then back to its centre.
// The true tip (the simulator's) only scores the run.
//
//   domo_tip_use --out DIR [--seed N] [--size 320x240|160x120] [--perfect-calibration]
//                [--radius M] [--laps N]
//
// Writes into DIR: log.jsonl (every 100 ms: stage, servo phase, the controlled tip and the goal through the
// robot's model, the true tip), trace.jsonl (Slate's trace), right_eye_*.png (the right eye at the key
// moments with x̂_t through the robot's model in green and the true tip in red), report.md.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "domo/skills/hand_eye.hpp"
#include "domo/vision/pinhole_camera.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/text.hpp"
#include "support/tip_use_rig.hpp"

using namespace domo;

namespace {

struct Options {
  std::string out;
  std::optional<std::uint64_t> seed;
  examples::EyeSize size;
  bool perfect_calibration = false;
  double radius = 0.03;  // m: the stirring circle
  int laps = 1;
};

struct GoalRecord {
  Vec3 goal_W = Vec3::Zero();
  double reached = -1.0;    // s from the goal's start until TipServo's tip was within reach_tolerance
  double true_error = 0.0;  // m: the true tip from the goal then (or at the goal's end)
};

constexpr double kReachTolerance = 0.015;  // m: a stirring goal counts as reached (ours)
constexpr double kGoalTime = 3.0;          // s at most per stirring goal (ours)

/// The right eye with x̂_t through the robot's model (green) and the true tip (red, the score).
cv::Mat annotate(const examples::TipUseRig& r, const std::string& label) {
  const robot::CameraFrame& f = r.rig.robot.latestFrame(robot::Eye::right);
  cv::Mat img = f.image.clone();
  const double t = r.rig.process->now();
  if (r.use->tip().tip_H.ok()) {
    skills::HandEye eyes(r.rig.robot.robotModel(), body::Side::right, robot::Eye::right);
    eyes.update(r.rig.bridge->state().angle);
    const vision::PinholeCamera model(r.rig.robot.eyeIntrinsics());
    if (const auto k = model.project(eyes.T_C_H() * r.use->tip().tip_H.value))
      cv::circle(img, cv::Point(int(k->x()), int(k->y())), 5, cv::Scalar(0, 255, 0), 1);
  }
  const vision::PinholeCamera truth(r.rig.robot.trueEyeIntrinsics(robot::Eye::right));
  if (const auto k = truth.project(r.rig.robot.cameraPose(robot::Eye::right), r.trueTipW()))
    cv::drawMarker(img, cv::Point(int(k->x()), int(k->y())), cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 8, 1);
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.2f s  %s", t, label.c_str());
  examples::outlinedText(img, buf, cv::Point(4, img.rows - 6), 0.35 * img.cols / 160.0, 2, cv::LINE_8);
  return img;
}

std::string vec(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.4f, %.4f, %.4f]", v.x(), v.y(), v.z());
  return buf;
}

int run(const Options& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const examples::OutputDir out(opt.out);
  examples::TipUseSetup setup;
  setup.calibration_seed = opt.seed.value_or(1);
  setup.perfect_calibration = opt.perfect_calibration;
  setup.image_width = opt.size.width;
  examples::TipUseRig r(setup);
  std::ofstream trace = out.open("trace.jsonl");
  r.rig.process->setTraceSink(&trace);
  std::ofstream log = out.open("log.jsonl");
  std::vector<std::string> pngs;
  auto snapshot = [&](const std::string& tag, const std::string& label) {
    const std::string name = "right_eye_" + tag + ".png";
    examples::writeImage(out.file(name), annotate(r, label));
    pngs.push_back(name);
  };
  int cycle = 0;
  r.after_cycle = [&] {
    if (++cycle % 10 == 0) {
      const skills::TipControlStatus& s = r.servo->lastStatus();
      log << "{\"t\": " << examples::fixed(r.rig.process->now(), 2) << ", \"stage\": \""
          << slate::toString(r.use->stage()) << "\", \"servo\": \"" << skills::toString(s.phase)
          << "\", \"tip_model_W\": " << vec(s.tip_W) << ", \"goal_W\": " << vec(r.goal->goal.target.tip_W)
          << ", \"goal_valid\": " << (r.goal->goal.target.valid ? "true" : "false")
          << ", \"true_tip_W\": " << vec(r.trueTipW()) << "}\n";
    }
  };

  snapshot("start", "start");
  r.request->set(true);
  double detect_at = -1.0, control_at = -1.0;
  r.runUntil(30.0,
             [&] { return r.use->stage() == slate::Stage::detect || r.use->outcome() != skills::TipUseOutcome::none; });
  if (r.use->stage() == slate::Stage::detect) {
    detect_at = r.rig.process->now();
    snapshot("presented", "presented: wiggle");
  }
  const bool estimated = r.untilControl(60.0);
  const double estimate_error = (r.use->tip().tip_H.value - r.rig.trueTipH()).norm();
  std::vector<GoalRecord> goals;
  bool arrived = false;
  Vec3 centre = Vec3::Zero();
  if (estimated) {
    control_at = r.rig.process->now();
    snapshot("estimated", "x_t estimated");
    // The stirring circle: 4 cm below where x̂_t is now, in a horizontal plane (ours).
    centre = r.estimatedTipW() + Vec3(0.0, 0.0, -0.04);
    const int n = 8 * opt.laps;
    for (int k = 0; k <= n; ++k) {
      GoalRecord g;
      const double a = 2.0 * M_PI * k / 8.0;
      g.goal_W = k < n ? Vec3(centre + opt.radius * Vec3(std::cos(a), std::sin(a), 0.0)) : centre;
      const bool final = k == n;
      r.setGoal(g.goal_W, final);
      const double t0 = r.rig.process->now();
      if (final) {
        arrived = r.runUntil(15.0, [&] { return r.use->outcome() != skills::TipUseOutcome::none; }) &&
                  r.use->outcome() == skills::TipUseOutcome::arrived;
        g.reached = arrived ? r.rig.process->now() - t0 : -1.0;
      } else {
        r.runUntil(0.05, [] { return false; });  // TipServo's status with this goal (the goal wire, the servo's tick)
        const bool reached = r.runUntil(kGoalTime, [&] { return r.servo->lastStatus().tip_error < kReachTolerance; });
        g.reached = reached ? r.rig.process->now() - t0 : -1.0;
      }
      g.true_error = (r.trueTipW() - g.goal_W).norm();
      goals.push_back(g);
      if (k == n / 2) snapshot("stirring", "stirring");
      if (r.use->outcome() != skills::TipUseOutcome::none && !final) break;
    }
    snapshot("end", std::string("end: ") + skills::toString(r.use->outcome()));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const bool in_hand = r.rig.robot.objectInHand("tool", body::Side::right);
  const bool success = arrived && in_hand;

  std::ofstream md = out.open("report.md");
  md << "# TipUse on the simulated Domo: find the spoon's tip and stir\n\n"
     << "`domo_tip_use` (examples/tip_use.cpp), calibration seed " << setup.calibration_seed << ", eye images "
     << r.rig.robot.eyeIntrinsics().width << "x" << r.rig.robot.eyeIntrinsics().height << ", "
     << (opt.perfect_calibration ? "perfect camera calibration" : "realistic calibration error") << ", "
     << examples::fixed(r.rig.process->now(), 1) << " s simulated in " << examples::fixed(wall, 1)
     << " s of wall time.\n\n"
     << "**Result: " << (success ? "success" : "no success") << "** — TipUse " << skills::toString(r.use->outcome())
     << "; the spoon is " << (in_hand ? "" : "not ") << "in the right hand at the end.\n\n"
     << "The spoon (22 mm handle) was put into the hand by the fixture; everything after that came from the "
        "measured joints and the rendered frames. The true tip only scores.\n\n"
     << "| what | value |\n|---|---|\n"
     << "| presentation done, wiggle begins (Detect) | "
     << (detect_at >= 0 ? examples::fixed(detect_at, 2) + " s" : "—") << " |\n"
     << "| x̂_t estimated (Control) | " << (control_at >= 0 ? examples::fixed(control_at, 2) + " s" : "—") << " |\n"
     << "| wiggles | " << r.use->estimates() << " |\n"
     << "| x̂_t against the true tip ({H}) | "
     << (estimated ? examples::fixed(1000 * estimate_error, 1) + " mm" : std::string("—")) << " |\n\n";
  if (!goals.empty()) {
    md << "## The stirring goals\n\nA circle of radius " << examples::fixed(1000 * opt.radius, 0)
       << " mm, 4 cm below where x̂_t was found, 8 goals per lap, then its centre (the final goal: TipUse "
          "succeeds when TipServo holds x̂_t within 1 cm of it). A stirring goal counts as reached when the "
          "controlled tip x̂_t is within "
       << examples::fixed(1000 * kReachTolerance, 0) << " mm (at most " << examples::fixed(kGoalTime, 0)
       << " s per goal). The true tip is off by x̂_t's error besides.\n\n"
       << "| goal | reached after (s) | true tip from the goal (mm) |\n|---|---|---|\n";
    for (std::size_t k = 0; k < goals.size(); ++k) {
      md << "| " << (k + 1 == goals.size() && arrived ? "centre (final)" : std::to_string(k + 1)) << " | "
         << (goals[k].reached >= 0 ? examples::fixed(goals[k].reached, 2) : std::string("not reached")) << " | "
         << examples::fixed(1000 * goals[k].true_error, 1) << " |\n";
    }
  }
  md << "\n## Pictures\n\n";
  for (const std::string& p : pngs) md << "![" << p << "](" << p << ")\n";
  md << "\nGreen circle: x̂_t through the robot's own model (the measured joints, the nominal camera); red cross: "
        "the true tip (the simulator's, for scoring).\n\nFiles: `log.jsonl` (every 100 ms), `trace.jsonl` (Slate's "
        "trace).\n";
  std::printf("%s: %s (TipUse %s, x_t %.1f mm off), %.1f s wall\n", opt.out.c_str(), success ? "success" : "no success",
              skills::toString(r.use->outcome()), estimated ? 1000 * estimate_error : -1.0, wall);
  return success ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"TipUse (thesis §9.5.4) on the simulated Domo: find the tip of the spoon in the hand and stir with it.",
               "domo_tip_use"};
  app.add_option("--out", opt.out, "output folder (log, trace, pictures, report)")->required();
  examples::addOptionalSeed(app, opt.seed, "seed of the camera calibration error (default 1)");
  examples::addEyeSize(app, opt.size);
  app.add_flag("--perfect-calibration", opt.perfect_calibration,
               "the robot knows its cameras exactly (default: the realistic calibration error)");
  app.add_option("--radius", opt.radius, "radius of the stirring circle, m")
      ->check(CLI::Range(0.005, 0.1))
      ->capture_default_str();
  app.add_option("--laps", opt.laps, "laps of the stirring circle")->check(CLI::Range(1, 10))->capture_default_str();
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_tip_use", [&] { return run(opt); });
}
