// domo_container_insert: ContainerInsert (thesis §10.3, Fig. 10-10, Fig. 10-13) end to end on the
// simulated Domo — the robot puts the spoon it holds into the cup on the table.
//
// A mixing spoon is put into Domo's right hand (a fixture: the simulator lays it across the palm and the
// fingers close on it) and its tip x̂_t is estimated by TipEstimate from a wiggle of the wrist; a paper cup
// stands on the table. ContainerInsert then works from the measured joints, x̂_t and the rendered eye
// frames only: OpeningDetector finds the cup's opening near the task's prior (InterestRegions on single
// images, 3D from the eye ray and the prior's rim height); PostureMove holds the spoon at 45° with x̂_t
// above the opening; TipPose brings x̂_t onto the eye ray through the opening; CompliantLower lowers the
// hand until the spoon's contact with the cup is felt. The simulator's truth only scores the run.
//
//   domo_container_insert --out DIR [--seed N] [--perfect-calibration] [--move-cup DX DY]
//
// Writes into DIR: log.jsonl (every 100 ms: stage, the opening, x̂_t through the robot's model, the true
// tip and rim centre), trace.jsonl (Slate's trace), right_eye_*.png (the right eye at the key moments:
// the opening taken in yellow, x̂_t through the robot's model in green, the true tip in red), report.md.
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
#include "support/container_rig.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/text.hpp"

using namespace domo;

namespace {

struct Options {
  std::string out;
  std::optional<std::uint64_t> seed;
  bool perfect_calibration = false;
  std::vector<double> move_cup;  // m: the cup moved by this while the spoon approaches (a fixture)
};

/// The right eye with the opening sighting (yellow), x̂_t through the robot's model (green), the true tip (red).
cv::Mat annotate(const examples::ContainerRig& r, const skills::OpeningSighting& s, const std::string& label) {
  const robot::CameraFrame f = r.rig.robot.latestFrame(robot::Eye::right);
  cv::Mat img = f.image.clone();
  if (s.status == Status::ok) {
    cv::circle(img, cv::Point(int(s.pixel.x()), int(s.pixel.y())), std::max(2, int(s.radius_px)),
               cv::Scalar(0, 255, 255), 1);
  }
  if (r.rig.estimate->latest().tip_H.ok()) {
    skills::HandEye eyes(r.rig.robot.robotModel(), body::Side::right, robot::Eye::right);
    eyes.update(r.rig.bridge->state().angle);
    const vision::PinholeCamera model(r.rig.robot.eyeIntrinsics());
    if (const auto k = model.project(eyes.T_C_H() * r.rig.estimate->latest().tip_H.value))
      cv::circle(img, cv::Point(int(k->x()), int(k->y())), 5, cv::Scalar(0, 255, 0), 1);
  }
  const vision::PinholeCamera truth(r.rig.robot.trueEyeIntrinsics(robot::Eye::right));
  if (const auto k = truth.project(r.rig.robot.cameraPose(robot::Eye::right), r.trueTipW()))
    cv::drawMarker(img, cv::Point(int(k->x()), int(k->y())), cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 8, 1);
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.2f s  %s", r.rig.process->now(), label.c_str());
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
  examples::ContainerSetup setup;
  setup.calibration_seed = opt.seed.value_or(1);
  setup.perfect_calibration = opt.perfect_calibration;
  examples::ContainerRig r(setup);
  std::ofstream trace = out.open("trace.jsonl");
  r.rig.process->setTraceSink(&trace);
  std::ofstream log = out.open("log.jsonl");
  std::vector<std::string> pngs;
  auto snapshot = [&](const std::string& tag, const std::string& label) {
    const std::string name = "right_eye_" + tag + ".png";
    examples::writeImage(out.file(name), annotate(r, r.detector->last(), label));
    pngs.push_back(name);
  };
  int cycle = 0;
  r.after_cycle = [&] {
    if (++cycle % 10 == 0) {
      const skills::ContainerInsert& s = *r.insert;
      log << "{\"t\": " << examples::fixed(r.rig.process->now(), 2) << ", \"stage\": \"" << slate::toString(s.stage())
          << "\", \"attempt\": " << s.attempts() << ", \"refinds\": " << s.refinds()
          << ", \"opening_found\": " << (s.openingFound() ? "true" : "false") << ", \"opening_W\": " << vec(s.opening())
          << ", \"tip_model_W\": " << vec(r.estimatedTipW()) << ", \"true_tip_W\": " << vec(r.trueTipW())
          << ", \"true_rim_W\": " << vec(r.trueOpeningW()) << ", \"arm\": \"" << r.armOwner() << "\"}\n";
    }
  };

  snapshot("start", "start");
  const bool estimated = r.estimateTip();
  const double estimate_error = (r.rig.estimate->latest().tip_H.value - r.rig.trueTipH()).norm();
  double found_at = -1.0, above_at = -1.0, start = -1.0, found_error = -1.0;
  bool moved = false;
  if (estimated && r.request()) {
    start = r.rig.process->now();
    r.runUntil(10.0,
               [&] { return r.insert->openingFound() || r.insert->outcome() != skills::ContainerInsertOutcome::none; });
    if (r.insert->openingFound()) {
      found_at = r.rig.process->now() - start;
      snapshot("opening", "opening found");
    }
    if (opt.move_cup.size() == 2) {
      r.runUntil(1.0, [] { return false; });
      r.moveContainer(Vec2(opt.move_cup[0], opt.move_cup[1]));
      moved = true;
    }
    r.runUntil(20.0, [&] {
      return r.insert->stage() == slate::Stage::control || r.insert->outcome() != skills::ContainerInsertOutcome::none;
    });
    if (r.insert->stage() == slate::Stage::control) {
      above_at = r.rig.process->now() - start;
      found_error = (r.insert->opening() - r.trueOpeningW()).norm();
      snapshot("above", "above the opening");
    }
    r.untilOutcome(30.0);
    snapshot("end", std::string("end: ") + skills::toString(r.insert->outcome()));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const bool inserted = r.insert->outcome() == skills::ContainerInsertOutcome::inserted;
  const bool in_cup = r.tipDepth() > 0.02 && r.tipFromAxis() < 0.04;
  const bool success = inserted && in_cup;

  std::ofstream md = out.open("report.md");
  md << "# ContainerInsert on the simulated Domo: the spoon into the cup\n\n"
     << "`domo_container_insert` (examples/container_insert.cpp), calibration seed " << setup.calibration_seed
     << ", eye images " << r.rig.robot.eyeIntrinsics().width << "x" << r.rig.robot.eyeIntrinsics().height << ", "
     << (opt.perfect_calibration ? "perfect camera calibration" : "realistic calibration error") << ", "
     << examples::fixed(r.rig.process->now(), 1) << " s simulated in " << examples::fixed(wall, 1)
     << " s of wall time.\n\n"
     << "**Result: " << (success ? "success" : "no success") << "** — ContainerInsert "
     << skills::toString(r.insert->outcome()) << "; the true tip is " << examples::fixed(1000 * r.tipDepth(), 1)
     << " mm below the rim and " << examples::fixed(1000 * r.tipFromAxis(), 1) << " mm from the cup's axis.\n\n"
     << "The spoon (26 mm handle) was put into the hand by the fixture and the cup placed on the table by the "
        "scenario; everything after that came from the measured joints and the rendered frames. The truth only "
        "scores.\n\n"
     << "| what | value |\n|---|---|\n"
     << "| x̂_t against the true tip ({H}) | "
     << (estimated ? examples::fixed(1000 * estimate_error, 1) + " mm" : std::string("—")) << " |\n"
     << "| the opening's prior from the true rim centre | " << examples::fixed(1000 * setup.prior_error.norm(), 1)
     << " mm |\n"
     << "| opening found after the request | " << (found_at >= 0 ? examples::fixed(found_at, 2) + " s" : "—") << " |\n"
     << "| the opening as the skill had it above the cup, from the true rim centre then | "
     << (found_error >= 0 ? examples::fixed(1000 * found_error, 1) + " mm" : std::string("—")) << " |\n"
     << "| the cup moved by the fixture | "
     << (moved ? examples::fixed(1000 * opt.move_cup[0], 0) + ", " + examples::fixed(1000 * opt.move_cup[1], 0) + " mm"
               : std::string("no"))
     << " |\n"
     << "| opening found again (moved) | " << r.insert->refinds() << " |\n"
     << "| above the opening (Control) | " << (above_at >= 0 ? examples::fixed(above_at, 2) + " s" : "—") << " |\n"
     << "| attempts | " << r.insert->attempts() << " |\n"
     << "| sensed depth of x̂_t below the rim at contact | " << examples::fixed(1000 * r.insert->contactDepth(), 1)
     << " mm |\n"
     << "| cup tilt at the end | " << examples::fixed(r.containerTilt(), 3) << " rad |\n\n"
     << "## Pictures\n\n";
  for (const std::string& p : pngs) md << "![" << p << "](" << p << ")\n";
  md << "\nYellow circle: the interest region taken as the opening in that frame; green circle: x̂_t through the "
        "robot's own model (the measured joints, the nominal camera); red cross: the true tip (the simulator's, for "
        "scoring).\n\nFiles: `log.jsonl` (every 100 ms), `trace.jsonl` (Slate's trace).\n";
  std::printf("%s: %s (ContainerInsert %s, tip %.1f mm below the rim), %.1f s wall\n", opt.out.c_str(),
              success ? "success" : "no success", skills::toString(r.insert->outcome()), 1000 * r.tipDepth(), wall);
  return success ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"ContainerInsert (thesis §10.3) on the simulated Domo: put the spoon in the hand into the cup.",
               "domo_container_insert"};
  app.add_option("--out", opt.out, "output folder (log, trace, pictures, report)")->required();
  examples::addOptionalSeed(app, opt.seed, "seed of the camera calibration error (default 1)");
  app.add_flag("--perfect-calibration", opt.perfect_calibration,
               "the robot knows its cameras exactly (default: the realistic calibration error)");
  app.add_option("--move-cup", opt.move_cup, "move the cup by DX DY (m) while the spoon approaches (a fixture)")
      ->expected(2)
      ->check(CLI::Range(-0.1, 0.1));
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_container_insert", [&] { return run(opt); });
}
