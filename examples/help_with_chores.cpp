// domo_help_with_chores: HelpWithChores (thesis §10.5, Fig. 10-21) on the simulated Domo — the main job.
//
// All task skills run concurrently on one Slate process (skills::ChoresSkills); the simulated person speaks
// through espeak-ng into the robot's microphone and VocalRequest (pocketsphinx) decides which skill to
// raise; the person hands things over and takes them back. Nothing is scripted on the robot's side: the
// scenario file scripts only the person and the world. The robot's camera calibration is off by the
// realistic error of docs/sim.md unless --perfect-calibration.
//
//   domo_help_with_chores --out DIR [--scenario FILE] [--seed N] [--duration S] [--size 160x120|320x240]
//                         [--text] [--no-video] [--perfect-calibration]
//
// Prints its progress (simulated and wall time, the step, the skill running and its stage). Writes into DIR:
// log.jsonl (every 100 ms: the step, the skills' stages, who drives each limb, the percepts, the person),
// trace.jsonl (Slate's trace), eyes.mp4 (both eyes, the right one with PersonDetect's face and hands and
// ShelfDetect's fiducials, the step and the stage), external.mp4 (the external view), step_<n>_*.png at each
// step's start and end, and report.md (each step: what was said, which skill, when it started and ended,
// its stage transitions with the percepts then, and the outcome). Exits 0 when no step failed (a step the
// person stopped or redirected did not fail), 3 when one did or nothing was asked.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"

#if defined(DOMO_HAVE_SPEECH)
#include <opencv2/imgproc.hpp>

#include "domo/speech/vocal_request.hpp"
#include "support/chores_rig.hpp"
#include "support/chores_steps.hpp"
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
  examples::EyeSize size{160, 120};
  bool text = false;
  bool video = true;
  bool perfect_calibration = false;
};

std::string stepLabel(const examples::ChoresStep* s) {
  if (!s) return "between steps";
  return "step " + std::to_string(s->index) + " \"" + s->phrase + "\"";
}

/// What ShelfDetect found in the last right-eye frame (nothing without rendered eyes).
const skills::ShelfPercept& lastShelf(const examples::ChoresRig& rig) {
  static const skills::ShelfPercept none{};
  return rig.shelf_runner ? rig.shelf_runner->last() : none;
}

/// The right eye as the robot sees it, with what PersonDetect and ShelfDetect found, and a caption.
cv::Mat rightEye(examples::ChoresRig& rig, double scale, const std::string& line1, const std::string& line2) {
  cv::Mat img;
  cv::resize(rig.robot.latestFrame(robot::Eye::right).image, img, cv::Size(), scale, scale, cv::INTER_NEAREST);
  if (rig.person_detector)
    examples::drawPersonPercept(img, rig.person_detector->last(),
                                double(img.cols) / rig.person_detector->params().width);
  const skills::ShelfPercept& shelf = lastShelf(rig);
  if (shelf.ok()) {
    for (const Vec2& px : shelf.pixel)
      cv::drawMarker(img, cv::Point(int(px.x() * scale), int(px.y() * scale)), cv::Scalar(0, 255, 255),
                     cv::MARKER_CROSS, int(8 * scale), 1);
  }
  examples::outlinedText(img, line1, cv::Point(4, img.rows - 22), 0.4, 2, cv::LINE_8);
  examples::outlinedText(img, line2, cv::Point(4, img.rows - 6), 0.4, 2, cv::LINE_8);
  return img;
}

int run(const Options& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  examples::ChoresSetup setup;
  if (!opt.scenario.empty()) setup.scenario = std::filesystem::absolute(opt.scenario).string();
  if (opt.seed) setup.seed = static_cast<std::int64_t>(*opt.seed);
  setup.person_script = true;  // the scenario scripts the person; the skills drive the robot
  setup.image_width = opt.size.width;
  setup.realistic_calibration = !opt.perfect_calibration;
  setup.trace_capacity = 1 << 15;
  setup.skills.vocal.listen = !opt.text;
  const examples::OutputDir out(opt.out);
  examples::ChoresRig rig(setup);
  const sim::Scenario& scenario = rig.robot.scenario();
  const double duration = opt.duration > 0.0 ? opt.duration : scenario.duration;

  std::ofstream trace = out.open("trace.jsonl");
  std::ofstream log = out.open("log.jsonl");
  examples::Mp4Writer eyes, external;
  const double scale = 320.0 / opt.size.width;  // the eye video's frames are 320 px wide
  if (opt.video) {
    eyes.open(out.file("eyes.mp4"), 15.0, cv::Size(640, 240), "domo_help_with_chores");
    external.open(out.file("external.mp4"), 15.0,
                  cv::Size(rig.robot.params().external_width, rig.robot.params().external_height),
                  "domo_help_with_chores");
  }
  examples::ChoresSteps steps(rig);
  std::vector<std::string> pngs;
  auto caption = [&](double t) {
    char b[256];
    const examples::ChoresStep* s = steps.current();
    std::snprintf(b, sizeof b, "t = %5.1f s  %s  %s", t, stepLabel(s).c_str(), steps.activity().c_str());
    return std::string(b);
  };
  auto eyeLine = [&](double t) {
    char b[160];
    std::snprintf(b, sizeof b, "t = %5.1f s  %s", t, stepLabel(steps.current()).c_str());
    return std::string(b);
  };
  auto snapshot = [&](const std::string& tag, double t) {
    const std::string eye = tag + "_eye.png", ext = tag + "_external.png";
    examples::writeImage(out.file(eye), rightEye(rig, scale, eyeLine(t), steps.activity()));
    cv::Mat view = rig.robot.renderExternal();
    examples::outlinedText(view, caption(t), cv::Point(8, view.rows - 10), 0.5, 2);
    examples::writeImage(out.file(ext), view);
    pngs.push_back(ext);
    pngs.push_back(eye);
  };

  std::size_t steps_seen = 0, ended_seen = 0;
  double last_print = -10.0;
  int i = -1;
  const double sim_time = examples::runChoresScenario(rig, steps, duration, [&] {
    ++i;
    rig.process->drainTrace(trace);
    const double t = rig.process->now();
    const bool changed = steps.changed();

    // Pictures at each step's start and end.
    if (steps.steps().size() > steps_seen) {
      steps_seen = steps.steps().size();
      snapshot("step_" + std::to_string(steps_seen) + "_start", t);
    }
    std::size_t ended = 0;
    for (const examples::ChoresStep& s : steps.steps()) ended += s.ended >= 0.0 ? 1 : 0;
    if (ended > ended_seen) {
      ended_seen = ended;
      snapshot("step_" + std::to_string(ended) + "_end", t);
    }

    if (changed || t - last_print >= 5.0) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      std::printf("[%6.1f s sim | %6.1f s wall] %s | %s | person: %s\n", t, wall, stepLabel(steps.current()).c_str(),
                  steps.activity().c_str(), rig.robot.person().currentAction().c_str());
      std::fflush(stdout);
      last_print = t;
    }
    if (i % 10 == 0) {
      const skills::ChoresSkills& s = rig.skills();
      std::ostringstream l;
      l.precision(4);
      l << "{\"t\": " << t << ", \"step\": " << (steps.current() ? steps.current()->index : 0)
        << ", \"activity\": " << examples::jsonString(steps.activity())
        << ", \"right_arm\": " << examples::jsonString(rig.owner(robot::Resource::right_arm))
        << ", \"left_arm\": " << examples::jsonString(rig.owner(robot::Resource::left_arm))
        << ", \"head\": " << examples::jsonString(rig.owner(robot::Resource::head))
        << ", \"face\": " << (s.chapter8.person_detect->output().value().face.ok() ? "true" : "false")
        << ", \"shelf\": " << (lastShelf(rig).ok() ? "true" : "false")
        << ", \"contact_right\": " << (s.right.contact.output().value().contact ? "true" : "false")
        << ", \"grasp_right\": " << (s.right.grasp.output().value().grasped ? "true" : "false")
        << ", \"grasp_left\": " << (s.left.grasp.output().value().grasped ? "true" : "false")
        << ", \"person\": " << examples::jsonString(rig.robot.person().currentAction()) << "}";
      log << l.str() << "\n";
    }
    if (i % 7 == 0 && (eyes.isOpen() || external.isOpen())) {  // about 15 frames per simulated second
      const std::string cap = caption(t);
      if (eyes.isOpen()) {
        cv::Mat left;
        cv::resize(rig.robot.latestFrame(robot::Eye::left).image, left, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
        cv::Mat pair;
        cv::hconcat(left, rightEye(rig, scale, eyeLine(t), steps.activity()), pair);
        eyes.write(pair);
      }
      if (external.isOpen()) {
        cv::Mat view = rig.robot.renderExternal();
        examples::outlinedText(view, cap, cv::Point(8, view.rows - 10), 0.5, 2);
        external.write(view);
      }
    }
  });
  snapshot("end", sim_time);
  rig.process->drainTrace(trace);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  // ---- the report ----
  const int n = static_cast<int>(steps.steps().size());
  const int ok = steps.succeeded();
  const int failed = steps.failed();
  const bool success = n > 0 && failed == 0;
  std::ofstream md = out.open("report.md");
  md << "# HelpWithChores on the simulated Domo\n\n"
     << "`domo_help_with_chores` (examples/help_with_chores.cpp), scenario `" << scenario.source << "` ("
     << scenario.name << "), seed " << scenario.seed << ": " << examples::fixed(sim_time, 1) << " s simulated in "
     << examples::fixed(wall, 1) << " s of wall time (" << examples::fixed(sim_time / wall, 2) << "× real time), eyes "
     << opt.size.width << "×" << opt.size.width * 3 / 4 << ", "
     << (opt.perfect_calibration ? "perfect camera calibration" : "the realistic calibration error") << ", "
     << (opt.text ? "the person's words on the text channel (no audio)"
                  : "the person's voice (espeak-ng) into the microphone, decoded by pocketsphinx")
     << ".\n\n"
     << "**Result: " << ok << " of " << n << " steps succeeded, " << failed
     << " failed** (a step the person "
        "stopped or redirected is neither). The person's script "
     << (rig.robot.person().idle() ? "ran to its end" : "had not ended") << " (" << rig.robot.person().finishedCount()
     << " actions done, " << rig.robot.person().failedCount() << " gave up waiting).\n\n"
     << "Each step opens when VocalRequest accepts a command and belongs to the task skill the command raises; "
        "it ends when that skill succeeds or gives up, when the next command redirects the robot, or when the run "
        "ends. The percepts in brackets are the robot's own at each stage change (ContactDetect and GraspDetect "
        "on each arm, PersonDetect's face): what the skill's rule saw when it moved on.\n\n"
     << "| step | the person said | heard (s) | skill | started (s) | ended (s) | took (s) | outcome |\n"
     << "|---|---|---:|---|---:|---:|---:|---|\n";
  for (const examples::ChoresStep& s : steps.steps()) {
    md << "| " << s.index << " | domo " << s.phrase << " | " << examples::fixed(s.heard, 2) << " | "
       << (s.skill.empty() ? "—" : s.skill) << " | " << (s.started >= 0 ? examples::fixed(s.started, 2) : "—") << " | "
       << (s.ended >= 0 ? examples::fixed(s.ended, 2) : "—") << " | "
       << (s.ended >= 0 ? examples::fixed(s.ended - s.heard, 1) : "—") << " | " << s.outcome << " |\n";
  }
  md << "\n## Stage transitions of each step's skill\n\n";
  for (const examples::ChoresStep& s : steps.steps()) {
    md << "- **Step " << s.index << "** (\"domo " << s.phrase << "\", " << (s.skill.empty() ? "—" : s.skill)
       << "): " << s.outcome << "\n";
    for (const std::string& tr : s.transitions) md << "  - " << tr << "\n";
  }
  md << "\n## What happened\n\n| t (s) | event |\n|---|---|\n";
  for (const examples::ChoresEvent& e : steps.events())
    md << "| " << examples::fixed(e.t, 2) << " | " << e.what << " |\n";
  md << "\n## Pictures\n\n";
  for (const std::string& p : pngs) md << "![" << p << "](" << p << ")\n";
  md << "\nRight eye: green box, a face found by the Viola-Jones detector (orange: followed by the block tracker); "
        "magenta, hands; yellow crosses, the shelf's fiducials found by ShelfDetect.\n\nFiles: `log.jsonl` (every "
        "100 ms), `trace.jsonl` (Slate's trace)"
     << (eyes.isOpen() ? ", `eyes.mp4` (left and right eye)" : "")
     << (external.isOpen() ? ", `external.mp4` (the external view)" : "") << ".\n";
  std::printf("%s: %d of %d steps succeeded, %d failed; %.1f s simulated in %.1f s wall\n", opt.out.c_str(), ok, n,
              failed, sim_time, wall);
  return success ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"HelpWithChores (thesis §10.5) on the simulated Domo: the person asks for help by voice.",
               "domo_help_with_chores"};
  app.add_option("--out", opt.out, "output folder (log, trace, videos, pictures, report)")->required();
  app.add_option("--scenario", opt.scenario, "scenario file (default: data/sim/scenarios/help_with_chores.json)");
  examples::addOptionalSeed(app, opt.seed, "seed of the person and the perception (default: the scenario's)");
  app.add_option("--duration", opt.duration, "at most this many simulated seconds (default: the scenario's)")
      ->check(examples::positive());
  examples::addEyeSize(app, opt.size);
  app.add_flag("--text", opt.text, "the person's words on the text channel instead of the microphone");
  app.add_flag("!--no-video", opt.video, "write no eyes.mp4 and external.mp4");
  app.add_flag("--perfect-calibration", opt.perfect_calibration,
               "the robot knows its cameras exactly (default: the realistic calibration error of docs/sim.md)");
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_help_with_chores", [&] { return run(opt); });
}

#else
int main() {
  std::fprintf(stderr, "domo_help_with_chores: built without the speech layer (DOMO_WITH_SPEECH=OFF)\n");
  return 2;
}
#endif
