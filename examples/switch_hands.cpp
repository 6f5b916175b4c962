// domo_switch_hands: SwitchHands (thesis §10.1, Fig. 10-2) on the simulated Domo — the robot finds the tip
// of an object in its right hand and passes the object to its left hand.
//
// The object is put into Domo's right hand by a fixture (the simulator lays it across the palm and the
// fingers close on it). From then on everything comes from the measured joints and the rendered eye
// frames: WristWiggle wiggles the object in front of the right eye while TipEstimate finds its tip x̂_t;
// SwitchHands then brings both arms to canonical poses planned from x̂_t, servoes the left palm above the
// object (PalmServo, its own PalmDetector on the frames, WatchHand on the left hand), lowers the holder's
// stiffness and the left hand (CompliantLower) until ContactDetect on the holder feels the touch, closes
// the left hand (PowerGrasp), and opens the right once GraspDetect on the left holds. The simulator's
// truth (where the object is) only scores the run.
//
//   domo_switch_hands --out DIR [--object NAME] [--seed N] [--tilt DEG] [--shift-error MM] [--open-loop]
//                     [--size 320x240|160x120] [--no-video]
//
// Writes into DIR: log.jsonl (every 100 ms: stage, attempt, both grasps, the holder's contact, PalmServo,
// and, to score, which hand holds the object), trace.jsonl (Slate's trace), right_eye_<stage>.png at each
// stage, external_end.png, switch_hands.mp4 (the external view with both eyes inset) and report.md.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/switch_hands_rig.hpp"
#include "support/text.hpp"

using namespace domo;

namespace {

struct Options {
  std::string out;
  std::string object = "mixing_spoon";
  std::optional<std::uint64_t> seed;
  examples::EyeSize size;
  bool video = true;
  double tilt_deg = 0.0;        // the grasp turned about the palm normal
  double shift_error_mm = 0.0;  // the grasp moved along the object's axis from its nominal place
  bool open_loop = false;       // the open-loop controller of Fig. 10-3: a fixed cylinder tip, no wiggle
};

struct Event {
  double t = 0.0;
  std::string what;
};

const char* phaseName(skills::MotorPhase p) {
  switch (p) {
    case skills::MotorPhase::idle: return "idle";
    case skills::MotorPhase::moving: return "moving";
    case skills::MotorPhase::arrived: return "arrived";
    case skills::MotorPhase::failed: return "failed";
  }
  return "?";
}

cv::Mat rightEye(const examples::SwitchHandsRig& r, const std::string& label) {
  cv::Mat img = r.rig.robot.latestFrame(robot::Eye::right).image.clone();
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.2f s  %s", r.rig.process->now(), label.c_str());
  examples::outlinedText(img, buf, cv::Point(4, img.rows - 6), 0.35 * img.cols / 160.0, 2, cv::LINE_8);
  return img;
}

int run(const Options& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const examples::OutputDir out(opt.out);
  const examples::SwitchHandsObject& object = examples::switchHandsObject(opt.object);
  examples::SwitchHandsSetup setup;
  setup.tool = examples::switchHandsToolSetup(object, opt.seed.value_or(1), opt.tilt_deg * M_PI / 180.0,
                                              0.001 * opt.shift_error_mm);
  setup.tool.image_width = opt.size.width;
  setup.fixed_tip = opt.open_loop;
  examples::SwitchHandsRig r(setup);
  r.detectPalm();
  if (opt.open_loop) r.fixed_tip->tip.tip_H = Stamped<Vec3>{0.0, Status::ok, examples::openLoopTip()};
  std::ofstream trace = out.open("trace.jsonl");
  r.rig.process->setTraceSink(&trace);
  std::ofstream log = out.open("log.jsonl");
  examples::Mp4Writer video;
  if (opt.video) video.open(out.file("switch_hands.mp4"), 15.0, cv::Size(640, 480), "domo_switch_hands");
  std::vector<std::string> pngs;
  std::vector<Event> events;
  auto snapshot = [&](const std::string& tag, const std::string& label) {
    const std::string name = "right_eye_" + tag + ".png";
    examples::writeImage(out.file(name), rightEye(r, label));
    pngs.push_back(name);
  };
  std::string phase = "wiggle";
  slate::Stage last_stage = r.sw->stage();
  int cycle = 0;
  r.after_cycle = [&] {
    ++cycle;
    const slate::Stage stage = r.sw->stage();
    if (stage != last_stage) {
      const std::string name(slate::toString(stage));
      events.push_back(
          {r.rig.process->now(), "SwitchHands " + name + " (attempt " + std::to_string(r.sw->attempts()) + ")"});
      snapshot(name + "_" + std::to_string(r.sw->attempts()), "SwitchHands: " + name);
      last_stage = stage;
    }
    if (cycle % 10 == 0) {
      const skills::GraspPercept& gr = r.right_grasp->value();
      const skills::GraspPercept& gl = r.left->grasp.output().value();
      const skills::TipControlStatus& ps = r.palm->lastStatus();
      log << "{\"t\": " << examples::fixed(r.rig.process->now(), 2) << ", \"phase\": \"" << phase << "\", \"stage\": \""
          << slate::toString(stage) << "\", \"attempt\": " << r.sw->attempts()
          << ", \"grasp_right\": " << (gr.grasped ? "true" : "false")
          << ", \"aperture_right\": " << examples::fixed(gr.aperture, 4)
          << ", \"grasp_left\": " << (gl.grasped ? "true" : "false")
          << ", \"aperture_left\": " << examples::fixed(gl.aperture, 4)
          << ", \"contact_right\": " << (r.right_contact->value().contact ? "true" : "false") << ", \"holder_move\": \""
          << phaseName(r.holder_move->status().value().phase) << "\", \"receiver_move\": \""
          << phaseName(r.receiver_move->status().value().phase) << "\", \"palm_servo\": \""
          << skills::toString(ps.phase) << "\", \"palm_error\": " << examples::fixed(ps.tip_error, 4)
          << ", \"in_right\": " << (r.rig.robot.objectInHand("tool", body::Side::right) ? "true" : "false")
          << ", \"in_left\": " << (r.rig.robot.objectInHand("tool", body::Side::left) ? "true" : "false") << "}\n";
    }
    if (video.isOpen() && cycle % 7 == 0) {
      char cap[200];
      std::snprintf(cap, sizeof cap, "t = %5.2f s  %s  SwitchHands: %s  attempt %d", r.rig.process->now(),
                    phase.c_str(), std::string(slate::toString(stage)).c_str(), r.sw->attempts());
      video.write(examples::eyesInset(r.rig.robot.renderExternal(), r.rig.robot.latestFrame(robot::Eye::right).image,
                                      r.rig.robot.latestFrame(robot::Eye::left).image, 3, cap));
    }
  };

  snapshot("start", "start: the object in the right hand");
  const double wiggle0 = r.rig.process->now();
  bool found = true;
  Vec3 x_hat = opt.open_loop ? r.fixed_tip->tip.tip_H.value : Vec3::Zero();
  if (opt.open_loop) {
    r.runUntil(1.0, [] { return false; });  // GraspDetect signals the fixture's grasp
    events.push_back({r.rig.process->now(), "open loop: the fixed cylinder tip, no wiggle"});
  } else {
    found = r.estimateTip();
    x_hat = r.rig.estimate->latest().tip_H.value;
    events.push_back({r.rig.process->now(), found ? "TipEstimate published x̂_t" : "TipEstimate found no tip"});
  }
  const double estimate_error = found ? (x_hat - r.rig.trueTipH()).norm() : -1.0;
  const double wiggle_time = r.rig.process->now() - wiggle0;
  double start = r.rig.process->now(), outcome_at = -1.0;
  if (found) {
    snapshot("estimated", "x_t estimated");
    phase = "switch";
    start = r.rig.process->now();
    r.request();
    r.runToOutcome(60.0);
    outcome_at = r.rig.process->now();
    events.push_back({r.rig.process->now(), std::string("SwitchHands: ") + skills::toString(r.sw->outcome())});
    phase = "after";
    r.runUntil(5.0, [] { return false; });  // the arms retract; the left hand's grasp must hold on its own
  }
  snapshot("end", std::string("end: ") + skills::toString(r.sw->outcome()));
  examples::writeImage(out.file("external_end.png"), r.rig.robot.renderExternal());
  pngs.push_back("external_end.png");
  r.rig.process->drainTrace(trace);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const examples::SwitchHandsScore score = r.score();
  const bool success = found && r.sw->outcome() == skills::SwitchHandsOutcome::switched && score.transferred();

  std::ofstream md = out.open("report.md");
  md << "# SwitchHands on the simulated Domo: " << object.name << " from the right hand to the left\n\n"
     << "`domo_switch_hands` (examples/switch_hands.cpp), object `" << object.name << "`, calibration seed "
     << setup.tool.calibration_seed << ", eye images " << r.rig.robot.eyeIntrinsics().width << "x"
     << r.rig.robot.eyeIntrinsics().height << ", realistic calibration error, "
     << examples::fixed(r.rig.process->now(), 1) << " s simulated in " << examples::fixed(wall, 1)
     << " s of wall time.\n\n"
     << "**Result: " << (success ? "success" : "no success") << "** — SwitchHands " << skills::toString(r.sw->outcome())
     << " after " << r.sw->attempts() << " attempt(s); 5 s later the object is "
     << (score.in_left    ? "in the left hand"
         : score.in_right ? "still in the right hand"
                          : "dropped")
     << ".\n\n"
     << "The object was put into the right hand by the fixture; everything after that came from the measured "
        "joints and the rendered frames. Where the object is (the simulator's truth) only scores.\n\n"
     << "| what | value |\n|---|---|\n"
     << "| x̂_t | "
     << (opt.open_loop ? "the open-loop controller's fixed cylinder tip" : "TipEstimate's, from the wiggle") << " |\n"
     << "| wiggle until x̂_t | " << (opt.open_loop ? std::string("—") : examples::fixed(wiggle_time, 2) + " s") << " |\n"
     << "| x̂_t against the true tip ({H}) | "
     << (found ? examples::fixed(1000 * estimate_error, 1) + " mm" : std::string("—")) << " |\n"
     << "| request to outcome | " << (outcome_at > 0 ? examples::fixed(outcome_at - start, 2) + " s" : std::string("—"))
     << " |\n"
     << "| ContactDetect on the holder triggered the grasp | "
     << (r.sw->contactTime() > start ? "yes, at " + examples::fixed(r.sw->contactTime() - start, 2) + " s" : "no")
     << " |\n"
     << "| PalmServo sightings used / rejected | " << r.palm->lastStatus().sightings_used << " / "
     << r.palm->lastStatus().sightings_rejected << " |\n\n"
     << "## What happened\n\n| t (s) | event |\n|---|---|\n";
  for (const Event& e : events) md << "| " << examples::fixed(e.t, 2) << " | " << e.what << " |\n";
  md << "\n## Pictures\n\n";
  for (const std::string& p : pngs) md << "![" << p << "](" << p << ")\n";
  md << "\nFiles: `log.jsonl` (every 100 ms), `trace.jsonl` (Slate's trace)"
     << (video.isOpen() ? ", `switch_hands.mp4` (the external view with both eyes inset)" : "") << ".\n";
  std::printf("%s: %s (SwitchHands %s, %d attempt(s), x_t %.1f mm off), %.1f s wall\n", opt.out.c_str(),
              success ? "success" : "no success", skills::toString(r.sw->outcome()), r.sw->attempts(),
              1000 * estimate_error, wall);
  return success ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{
      "SwitchHands (thesis §10.1) on the simulated Domo: find the tip of the object in the right hand and "
      "pass the object to the left hand.",
      "domo_switch_hands"};
  app.add_option("--out", opt.out, "output folder (log, trace, pictures, video, report)")->required();
  std::vector<std::string> names;
  for (const examples::SwitchHandsObject& o : examples::switchHandsObjects()) names.push_back(o.name);
  app.add_option("--object", opt.object, "the object in the right hand")
      ->check(CLI::IsMember(names))
      ->capture_default_str();
  examples::addOptionalSeed(app, opt.seed, "seed of the camera calibration error (default 1)");
  examples::addEyeSize(app, opt.size);
  app.add_option("--tilt", opt.tilt_deg,
                 "the grasp turned about the palm normal, degrees (an experiment trial's "
                 "tilt_deg)")
      ->check(CLI::Range(-30.0, 30.0));
  app.add_option("--shift-error", opt.shift_error_mm,
                 "the grasp moved along the object's axis from its nominal place, mm (an experiment trial's "
                 "shift_mm minus the object's nominal shift)")
      ->check(CLI::Range(-50.0, 50.0));
  app.add_flag("--open-loop", opt.open_loop,
               "the open-loop controller of Fig. 10-3: SwitchHands with the fixed tip of a straight hose, no wiggle");
  app.add_flag("!--no-video", opt.video, "no MP4 video");
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_switch_hands", [&] { return run(opt); });
}
