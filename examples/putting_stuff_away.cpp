// domo_putting_stuff_away: PuttingStuffAway (thesis §10.4, Fig. 10-16) on the simulated Domo — the task
// skill that layers SurfaceTest, AssistedGrasp and SurfacePlace: ShelfDetect finds the shelf's fiducials,
// SurfaceTest touches the shelf, AssistedGrasp takes the bottle the person hands over, the shelf is looked
// at again, and SurfacePlace stands the bottle on it (its tip from GraspTipPrior: the measured grasp and
// the prior "a bottle of length L"). The set-up is shared with the tests
// (support/putting_stuff_away_rig.hpp); the simulator's truth only scores the run.
//
//   domo_putting_stuff_away --out DIR [--scenario FILE] [--take-away] [--size 160x120|320x240]
//                           [--perfect-calibration]
//
// With --take-away the person takes the bottle back out of the hand once SurfacePlace carries it toward
// the shelf (the recovery of §10.4: AssistedGrasp waits for another hand-over); a scenario with shelf
// `moves` shows the other one (the shelf tested again). Writes into DIR: log.jsonl (every 100 ms: the
// stages of the four skills, the grasp, who owns the head and the arm, and, to score, where the bottle is),
// trace.jsonl (Slate's trace), right_eye_<n>_<stage>.png at each of PuttingStuffAway's stages,
// external_end.png and report.md (each stage's times, the outcome). Exits 0 when the bottle stands on the
// shelf, 1 when it does not, 2 on bad input.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "domo/core/data_path.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/putting_stuff_away_rig.hpp"
#include "support/text.hpp"

using namespace domo;
using slate::Stage;

namespace {

struct Options {
  std::string out;
  std::string scenario = dataPath("skills/scenarios/putting_stuff_away.json");
  examples::EyeSize size{160, 120};
  bool perfect_calibration = false;
  bool take_away = false;
};

struct StageSpan {
  Stage stage;
  double start, end;
};

std::string name(Stage s) { return std::string(slate::toString(s)); }
const char* yes(bool b) { return b ? "true" : "false"; }

int run(const Options& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const examples::OutputDir out(opt.out);
  const sim::Scenario scenario = sim::loadScenario(opt.scenario);
  examples::PuttingStuffAwayRig r(
      scenario, examples::puttingStuffAwaySimParams(opt.size.width, opt.size.height, opt.perfect_calibration), {},
      "bottle", 8192);
  std::ofstream trace = out.open("trace.jsonl");
  r.process->setTraceSink(&trace);
  std::ofstream log = out.open("log.jsonl");
  std::vector<StageSpan> spans;
  std::vector<std::string> pngs;
  auto snapshot = [&](Stage s) {
    cv::Mat img = r.robot.latestFrame(robot::Eye::right).image.clone();
    if (img.empty()) return;
    char label[120];
    std::snprintf(label, sizeof label, "%.2f s  PuttingStuffAway: %s", r.process->now(), name(s).c_str());
    examples::outlinedText(img, label, cv::Point(4, img.rows - 6), 0.35 * img.cols / 160.0, 2, cv::LINE_8);
    const std::string file = "right_eye_" + std::to_string(spans.size()) + "_" + name(s) + ".png";
    examples::writeImage(out.file(file), img);
    pngs.push_back(file);
  };
  int cycle = 0;
  bool taken_away = false;
  r.after_cycle = [&] {
    ++cycle;
    const Stage s = r.skill->stage();
    if (spans.empty() || spans.back().stage != s) {
      if (!spans.empty()) spans.back().end = r.process->now();
      spans.push_back({s, r.process->now(), -1.0});
      snapshot(s);
    }
    if (opt.take_away && !taken_away && r.s.surface_place->stage() == Stage::precondition) {
      r.takeAway();  // the person takes the bottle back while SurfacePlace carries it
      taken_away = true;
    }
    if (cycle % 10 == 0) {
      const Vec3 b = r.robot.objectPose("bottle").translation();
      log << "{\"t\": " << examples::fixed(r.process->now(), 2) << ", \"stage\": \"" << slate::toString(s)
          << "\", \"surface_test\": \"" << slate::toString(r.s.surface_test->stage()) << "\", \"assisted_grasp\": \""
          << slate::toString(r.c.assisted_grasp->stage()) << "\", \"surface_place\": \""
          << slate::toString(r.s.surface_place->stage())
          << "\", \"grasped\": " << yes(r.arm->grasp.output().value().grasped)
          << ", \"aperture\": " << examples::fixed(r.arm->grasp.output().value().aperture, 4) << ", \"head\": \""
          << r.owner(robot::Resource::head) << "\", \"right_arm\": \"" << r.owner(robot::Resource::right_arm)
          << "\", \"bottle\": [" << examples::fixed(b.x(), 3) << ", " << examples::fixed(b.y(), 3) << ", "
          << examples::fixed(b.z(), 3) << "], \"in_hand\": " << yes(r.inHand()) << "}\n";
    }
  };
  r.request->set(true);  // "Domo, put this on the shelf"
  const bool finished = r.runUntil([&] { return r.finished(); }, scenario.duration);
  r.request->set(false);
  r.run(2.0);  // RetractArm; the bottle settles
  if (!spans.empty() && spans.back().end < 0.0) spans.back().end = r.process->now();
  examples::writeImage(out.file("external_end.png"), r.robot.renderExternal());
  pngs.push_back("external_end.png");
  r.process->drainTrace(trace);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double tilt = r.tiltDeg();
  const bool on_board = r.onTheBoard(), in_hand = r.inHand();
  const bool success = finished && r.skill->successes() == 1 && on_board && tilt < 20.0 && !in_hand;

  std::ofstream md = out.open("report.md");
  md << "# PuttingStuffAway on the simulated Domo\n\n"
     << "Scenario `" << opt.scenario << "`, eyes " << opt.size.width << "×" << opt.size.height << ", "
     << (opt.perfect_calibration ? "perfect camera calibration" : "realistic calibration error")
     << (opt.take_away ? ", the person takes the bottle back once" : "") << "; " << examples::fixed(r.process->now(), 1)
     << " s simulated in " << examples::fixed(wall, 1) << " s.\n\n"
     << "| | |\n|---|---|\n"
     << "| result | " << (success ? "**success**" : "**failure**") << " |\n"
     << "| outcome | " << skills::toString(r.skill->outcome())
     << " (last retry: " << skills::toString(r.skill->lastRetry()) << ") |\n"
     << "| SurfaceTest runs | " << r.skill->tests() << " (shelf seen moved " << r.skill->shelfMoves() << "×) |\n"
     << "| shelf top (SurfaceTest) | " << examples::fixed(r.skill->surface().height.value, 3) << " m |\n"
     << "| ShelfDetect's edge at the last look, from the tested edge | "
     << examples::fixed(1000.0 * r.skill->edgeShift(), 0) << " mm |\n"
     << "| AssistedGrasp runs | " << r.skill->takes() << " (the item lost " << r.skill->itemsLost() << "×; "
     << r.hand_overs << " hand-over(s) by the person) |\n"
     << "| SurfacePlace runs | " << r.skill->places() << ", placement "
     << (r.s.surface_place->decision().ok() ? skills::toString(r.s.surface_place->decision().placement) : "—")
     << ", η = " << examples::fixed(r.s.surface_place->decision().stability, 2) << " |\n"
     << "| bottle at the end (truth) | tilt " << examples::fixed(tilt, 1) << "°, "
     << (on_board ? "on the board" : "not on the board") << (in_hand ? ", touching the hand" : "") << " |\n\n"
     << "## Stages of PuttingStuffAway\n\n| stage | from (s) | to (s) | duration (s) |\n|---|---|---|---|\n";
  for (const StageSpan& sp : spans)
    md << "| " << name(sp.stage) << " | " << examples::fixed(sp.start, 2) << " | " << examples::fixed(sp.end, 2)
       << " | " << examples::fixed(sp.end - sp.start, 2) << " |\n";
  md << "\nReady waits for ShelfDetect; Compensatory looks at the shelf and runs SurfaceTest; Precondition looks "
        "again and runs AssistedGrasp; Detect waits for RetractArm and compares the shelf with the tested one; "
        "Control runs SurfacePlace (docs/putting-stuff-away.md).\n\n"
     << "Sensed by the robot: the shelf's fiducials (ShelfDetect), its height (SurfaceTest's hand on it), the "
        "person (PersonDetect), the hand-over and the grasp (ContactDetect, GraspDetect), the arm's pose from "
        "the measured joints. Prior knowledge: the object is a bottle of length "
     << examples::fixed(scenario.findObject("bottle")->length, 3)
     << " m (GraspTipPrior's tip). The simulator's truth appears only in the row marked truth and the result.\n\n"
     << "Files: `log.jsonl` (every 100 ms), `trace.jsonl` (Slate's trace)";
  for (const std::string& p : pngs) md << ", `" << p << "`";
  md << ".\n";
  std::cout << (success ? "success" : "failure") << ": " << skills::toString(r.skill->outcome()) << ", report in "
            << opt.out << "/report.md\n";
  return success ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{
      "PuttingStuffAway (thesis §10.4) on the simulated Domo: the bottle a person hands over put on the shelf.",
      "domo_putting_stuff_away"};
  app.add_option("--out", opt.out, "output folder (log, trace, pictures, report)")->required();
  app.add_option("--scenario", opt.scenario,
                 "scenario with a shelf in reach of the right arm and a person holding \"bottle\"")
      ->capture_default_str();
  app.add_flag("--take-away", opt.take_away, "the person takes the bottle back once, while SurfacePlace carries it");
  examples::addEyeSize(app, opt.size);
  app.add_flag("--perfect-calibration", opt.perfect_calibration,
               "the robot knows its cameras exactly (default: the realistic calibration error of docs/sim.md)");
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  try {
    return run(opt);
  } catch (const std::exception& ex) {
    std::cerr << "domo_putting_stuff_away: " << ex.what() << "\n";
    return 2;
  }
}
