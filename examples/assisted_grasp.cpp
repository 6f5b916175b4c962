// domo_assisted_grasp: AssistedGrasp (thesis §8.2, Fig. 8-8) end to end on the simulated Domo.
//
// The person of the hand-over scenario says "Domo, take" and holds out a bottle; Domo finds their
// face (PersonDetect, §8.1.2), looks at them (PersonSeek, §8.1.3), reaches out with its open hand
// toward their midriff (PersonReach), lowers its arm stiffness (StiffnessAdapt, §7.1), waits for the
// bottle (ContactDetect, §7.2), closes its hand (PowerGrasp), checks the grasp (GraspDetect with the
// learned g_a(Θ), §7.3) and brings the bottle to its side (RetractArm) — or cues the person again.
//
//   domo_assisted_grasp --out DIR [--seed N] [--scenario FILE] [--duration S] [--size 320x240|160x120]
//                       [--no-video] [--request-at S] [--perfect-calibration]
//
// The robot's camera calibration is off by SimParams' realistic error (docs/sim.md, "Camera poses
// and calibration error") unless --perfect-calibration is given.
//
// Writes into DIR: log.jsonl (one line every 100 ms: the skill's stage, who owns each limb, what the
// robot perceives, what the person does), trace.jsonl (Slate's trace: every stage change and change
// of ownership), right_eye_*.png (the right eye with PersonDetect's face and hands at the key
// moments) and external_*.png (the external view then), assisted_grasp.mp4 (the external view with both eyes inset), report.md (what happened,
// timings, success). Skills are requested when the person says "domo take" (the text channel of the
// simulated microphone), or at --request-at seconds if nothing is said.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <cstdint>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "domo/core/data_path.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/perception_runner.hpp"
#include "domo/slate/process.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/person_overlay.hpp"
#include "support/text.hpp"

using namespace domo;

namespace {

struct Options {
  std::string out;
  std::string scenario;
  std::optional<std::uint64_t> seed;
  double duration = -1.0;
  examples::EyeSize size;
  bool video = true;
  double request_at = 1.0;
  bool perfect_calibration = false;
};

/// The right eye with what PersonDetect found (face box, hands, waving) and the stage.
cv::Mat annotate(const cv::Mat& eye, const skills::PersonPercept& p, double scale, const std::string& stage, double t) {
  cv::Mat img = eye.clone();
  examples::drawPersonPercept(img, p, scale);
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.2f s  %s%s", t, stage.c_str(), p.waving ? "  waving" : "");
  examples::outlinedText(img, buf, cv::Point(4, img.rows - 6), 0.35 * scale, 2, cv::LINE_8);
  return img;
}

struct Event {
  double t;
  std::string what;
};

}  // namespace

int run(const Options& opt);

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"AssistedGrasp (thesis §8.2) end to end on the simulated Domo: the person hands over a bottle.",
               "domo_assisted_grasp"};
  app.add_option("--out", opt.out, "output folder (log, trace, pictures, video, report)")->required();
  examples::addOptionalSeed(app, opt.seed, "seed of the person and the perception (default: the scenario's)");
  app.add_option("--scenario", opt.scenario, "scenario file (default: data/sim/scenarios/handover.json)");
  app.add_option("--duration", opt.duration, "simulated seconds (default: the scenario's)")
      ->check(examples::positive());
  examples::addEyeSize(app, opt.size);
  app.add_flag("!--no-video", opt.video, "write no assisted_grasp.mp4");
  app.add_flag("--perfect-calibration", opt.perfect_calibration,
               "the robot knows its cameras exactly (default: the realistic calibration error of docs/sim.md)");
  app.add_option("--request-at", opt.request_at,
                 "request AssistedGrasp at this time if nothing was said, s (negative: only when asked)")
      ->capture_default_str();
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_assisted_grasp", [&] { return run(opt); });
}

int run(const Options& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  sim::Scenario scenario =
      sim::loadScenario(opt.scenario.empty() ? dataPath("sim/scenarios/handover.json") : opt.scenario);
  scenario.robot.script.clear();  // the skills drive the robot
  if (opt.seed) scenario.seed = *opt.seed;
  const double duration = opt.duration > 0.0 ? opt.duration : scenario.duration;
  const examples::OutputDir out(opt.out);

  sim::SimParams sp;
  sp.image_width = opt.size.width;
  sp.image_height = opt.size.height;
  if (!opt.perfect_calibration) sp.calibration = sim::CalibrationError::realistic();
  sim::SimRobot robot(scenario, sp);
  const kinematics::BodyKit kit(robot.robotModel());
  SteppedClock clock;
  clock.attach(robot);
  slate::ProcessParams pp;
  pp.name = "assisted_grasp";
  pp.trace_capacity = 1 << 14;
  slate::Process process(clock, pp);
  robot::RobotBridge bridge(process, robot);
  skills::LatestValue<skills::PersonPercept> percepts;
  skills::CooperativeSkills s = skills::CooperativeSkills::declare(process, bridge, kit, percepts);
  auto& take = process.add<skills::TaskRequest>("TakeRequest", *s.task, *s.assisted_grasp);
  skills::PersonDetectorParams dp;
  dp.ses_origin_W = skills::egoSphereOrigin(robot.robotModel());
  dp.seed = scenario.seed;
  skills::PersonDetector detector(dp);
  skills::PerceptionRunner perception(robot, detector, percepts);
  std::ofstream trace = out.open("trace.jsonl");
  process.setTraceSink(&trace);
  process.start();

  std::ofstream log = out.open("log.jsonl");
  examples::Mp4Writer video;
  if (opt.video) {
    video.open(out.file("assisted_grasp.mp4"), 15.0, cv::Size(sp.external_width, sp.external_height),
               "domo_assisted_grasp");
  }
  const double scale = double(opt.size.width) / dp.width;
  std::vector<Event> events;
  std::vector<std::string> pngs;
  auto snapshot = [&](const std::string& tag) {
    const std::string name = "right_eye_" + tag + ".png";
    examples::writeImage(out.file(name),
                         annotate(robot.latestFrame(robot::Eye::right).image, detector.last(), scale,
                                  std::string(slate::toString(s.assisted_grasp->stage())), process.now()));
    pngs.push_back(name);
    if (tag != "face") {
      const std::string ext = "external_" + tag + ".png";
      examples::writeImage(out.file(ext), robot.renderExternal());
      pngs.push_back(ext);
    }
  };

  slate::Stage last_stage = s.assisted_grasp->stage();
  std::string last_arm, last_hand;
  bool requested = false, saw_face = false, snapped_grasp = false;
  double first_face = -1.0, request_time = -1.0, reach_start = -1.0, offer_time = -1.0, grasp_time = -1.0,
         success_time = -1.0;
  std::string trigger_detector;  // which of ContactDetect's detectors signalled the grasp
  double trigger_torque = 0.0;   // N m, the largest |e| of the shoulder and upper-arm joints then
  const int cycles = static_cast<int>(std::lround(duration * 100));
  for (int i = 0; i < cycles; ++i) {
    skills::runWithPerception(process, perception, 0.01);
    const double t = process.now();
    // "Domo, take" on the text channel of the microphone requests AssistedGrasp.
    for (const sim::HeardSpeech& h : robot.takeUtterances()) {
      events.push_back({t, "the person says \"" + h.text + "\""});
      if (!requested && h.text.find("take") != std::string::npos) {
        requested = true;
        request_time = t;
        take.set(true);
        events.push_back({t, "AssistedGrasp requested"});
      }
    }
    if (!requested && t >= opt.request_at && opt.request_at >= 0.0) {
      requested = true;
      request_time = t;
      take.set(true);
      events.push_back({t, "AssistedGrasp requested (nothing was said)"});
    }
    const skills::PersonState& person = s.person_detect->output().value();
    if (!saw_face && person.face.ok()) {
      saw_face = true;
      first_face = t;
      events.push_back({t, "PersonDetect: a face"});
      snapshot("face");
    }
    const slate::Stage stage = s.assisted_grasp->stage();
    if (stage != last_stage) {
      events.push_back({t, std::string("AssistedGrasp: ") + std::string(slate::toString(last_stage)) + " -> " +
                               std::string(slate::toString(stage))});
      if (stage == slate::Stage::precondition && reach_start < 0.0) reach_start = t;
      if (stage == slate::Stage::detect) {
        offer_time = t;
        snapshot("offer");
      }
      if (stage == slate::Stage::control) {
        grasp_time = t;
        const skills::ContactState& c = s.contact->output().value();
        trigger_detector = c.source == learning::ContactSource::motion ? "motion" : "force";
        trigger_torque = c.torque_error.head<3>().cwiseAbs().maxCoeff();
        events.push_back(
            {t, std::string("  triggered by ") + (s.assisted_grasp->lastTrigger() == skills::HandOverTrigger::contact
                                                      ? "ContactDetect (" + trigger_detector + " detector)"
                                                      : std::string("the offer timeout"))});
      }
      last_stage = stage;
    }
    if (success_time < 0.0 && s.assisted_grasp->successes() > 0) {
      success_time = t;
      events.push_back({t, "AssistedGrasp: success (GraspDetect, g_a = " +
                               std::to_string(int(std::lround(1000 * s.grasp->output().value().aperture))) + " mm)"});
    }
    if (!snapped_grasp && s.grasp->output().value().grasped) {
      snapped_grasp = true;
      snapshot("grasp");
    }
    const std::string arm = bridge.ownerName(robot::Resource::right_arm);
    const std::string hand = bridge.ownerName(robot::Resource::right_hand);
    if (arm != last_arm) events.push_back({t, "right arm: " + arm});
    if (hand != last_hand) events.push_back({t, "right hand: " + hand});
    last_arm = arm;
    last_hand = hand;

    if (i % 10 == 0) {
      const skills::GraspPercept& g = s.grasp->output().value();
      const skills::ContactState& c = s.contact->output().value();
      std::ostringstream l;
      l.precision(4);
      l << "{\"t\": " << t << ", \"stage\": " << examples::jsonString(std::string(slate::toString(stage)))
        << ", \"arm\": " << examples::jsonString(arm) << ", \"hand\": " << examples::jsonString(hand)
        << ", \"head\": " << examples::jsonString(bridge.ownerName(robot::Resource::head))
        << ", \"seek\": " << int(s.person_seek->mode()) << ", \"face\": " << (person.face.ok() ? "true" : "false");
      if (person.face.ok()) {
        l << ", \"face_S\": [" << person.face.value.theta << ", " << person.face.value.phi << ", "
          << person.face.value.r << "]";
      }
      l << ", \"waving\": " << (person.waving.ok() ? "true" : "false")
        << ", \"contact\": " << (c.contact ? "true" : "false") << ", \"hand_speed\": " << c.hand_speed
        << ", \"grasped\": " << (g.grasped ? "true" : "false") << ", \"aperture\": " << g.aperture
        << ", \"cues\": " << s.assisted_grasp->totalCues()
        << ", \"person\": " << examples::jsonString(robot.person().currentAction())
        << ", \"person_holding\": " << examples::jsonString(robot.person().holding(0)) << ", \"bottle_in_hand\": "
        << (scenario.findObject("bottle") && robot.objectInHand("bottle", body::Side::right) ? "true" : "false") << "}";
      log << l.str() << "\n";
    }
    if (video.isOpen() && i % 7 == 0) {  // about 15 frames per simulated second
      const cv::Mat right = annotate(robot.latestFrame(robot::Eye::right).image, detector.last(), scale,
                                     std::string(slate::toString(stage)), t);
      char cap[200];
      std::snprintf(cap, sizeof cap, "t = %5.2f s  AssistedGrasp: %s  arm: %s  person: %s", t,
                    std::string(slate::toString(stage)).c_str(), arm.c_str(), robot.person().currentAction().c_str());
      video.write(
          examples::eyesInset(robot.renderExternal(), right, robot.latestFrame(robot::Eye::left).image, 3, cap));
    }
    if (i % 100 == 0)
      std::fprintf(stderr, "\r%5.1f / %.1f s  %s      ", t, duration, std::string(slate::toString(stage)).c_str());
  }
  std::fprintf(stderr, "\n");
  snapshot("end");
  process.drainTrace(trace);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  const bool holding = scenario.findObject("bottle") && robot.objectInHand("bottle", body::Side::right);
  const bool success = s.assisted_grasp->successes() > 0 && holding;
  std::ofstream md = out.open("report.md");
  md << "# AssistedGrasp on the simulated Domo\n\n"
     << "`domo_assisted_grasp` (examples/assisted_grasp.cpp), scenario `" << scenario.source << "` (" << scenario.name
     << "), seed " << scenario.seed << ", " << duration << " s simulated in " << std::round(wall * 10) / 10
     << " s of wall time (" << std::round(duration / wall * 100) / 100 << "x real time), eye images " << opt.size.width
     << "x" << opt.size.height << ", "
     << (opt.perfect_calibration ? "perfect camera calibration" : "realistic calibration error") << ".\n\n"
     << "**Result: " << (success ? "success" : "no success") << "** — the bottle is " << (holding ? "" : "not ")
     << "in Domo's right hand at the end; AssistedGrasp succeeded " << s.assisted_grasp->successes()
     << " time(s), failed " << s.assisted_grasp->failures() << " time(s) and cued the person "
     << s.assisted_grasp->totalCues() << " more time(s).\n\n"
     << "## Timings\n\n| what | time (s) |\n|---|---|\n";
  auto row = [&](const char* what, double t) {
    char buf[160];
    if (t >= 0.0)
      std::snprintf(buf, sizeof buf, "| %s | %.2f |\n", what, t);
    else
      std::snprintf(buf, sizeof buf, "| %s | — |\n", what);
    md << buf;
  };
  row("AssistedGrasp requested", request_time);
  row("first face (PersonDetect)", first_face);
  row("reach begins (Precondition)", reach_start);
  row("hand offered, stiffness lowered (Detect)", offer_time);
  row("grasp begins (Control)", grasp_time);
  row("grasp confirmed (GraspDetect), RetractArm takes the arm", success_time);
  if (grasp_time >= 0.0) {
    if (s.assisted_grasp->lastTrigger() == skills::HandOverTrigger::contact) {
      md << "\nThe grasp was triggered by ContactDetect's " << trigger_detector
         << " detector: the person pressed the bottle into the palm (a press of "
         << examples::fixed(robot.person().lastPressPeak(), 1) << " N peak drawn for this run, "
         << examples::fixed(robot.person().lastPressApplied(), 1)
         << " N felt by the hand's contacts in the simulation), and the largest shoulder and upper-arm torque error "
            "|τ_dyn − τ_sense| at the trigger was "
         << examples::fixed(trigger_torque, 2) << " N m.\n";
    } else {
      md << "\nThe grasp was triggered by the offer timeout (no contact was felt; docs/skills.md).\n";
    }
  }
  md << "\n## What happened\n\n| t (s) | event |\n|---|---|\n";
  for (const Event& e : events) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "| %.2f | ", e.t);
    md << buf << e.what << " |\n";
  }
  md << "\n## Pictures\n\n";
  for (const std::string& p : pngs) md << "![" << p << "](" << p << ")\n";
  md << "\nGreen box: a face detected by the Viola-Jones detector; orange: followed by the block tracker; magenta: "
        "hands (skin-coloured moving interest regions).\n\nFiles: `log.jsonl` (every 100 ms), `trace.jsonl` (Slate's "
        "trace)"
     << (video.isOpen() ? ", `assisted_grasp.mp4` (external view, both eyes inset)" : "") << ".\n";
  std::printf("%s: %s (bottle %sin hand), %zu events, %.1f s wall for %.1f s simulated\n", opt.out.c_str(),
              success ? "success" : "no success", holding ? "" : "not ", events.size(), wall, duration);
  return success ? 0 : 3;
}
