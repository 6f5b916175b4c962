// domo_bimanual_fixture: BimanualFixture (thesis §10.2, Fig. 10-5) end to end on the simulated Domo — the
// robot holds a box between its palms toward the person, keeps it through the person's pull, and lowers
// it onto the table when asked.
//
// The person is found by PersonDetect on the rendered right-eye frames; "domo hold this" is the request
// (a TaskRequest); BimanualCue raises both arms toward the person; the box is put between the palms by a
// fixture (pressed into the right palm and held there until BimanualServo holds it); the person pulls the box
// toward themselves; "lower the box" (a second request) runs BimanualPlace. Every decision comes from the
// measured joints and torques and the face PersonDetect finds; the simulator's box pose only scores.
//
//   domo_bimanual_fixture --out DIR [--size 320x240|160x120] [--pull M] [--hold S] [--perfect-calibration]
//
// Writes into DIR: log.jsonl (every 100 ms: stage, BimanualServo's phase, width, heading, the measured box
// centre and its target, the springs' |f_b|, |t_b|, |m_b|, the true box centre), trace.jsonl (Slate's
// trace), right_eye_*.png (the right eye at the key moments), report.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "support/bimanual_rig.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/text.hpp"

using namespace domo;

namespace {

struct Options {
  std::string out;
  examples::EyeSize size{160, 120};
  double pull = 0.15;  // m the person's grip moves the box toward themselves
  double hold = 3.0;   // s held before the pull and again before the lower request
  bool perfect_calibration = false;
};

std::string vec(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.4f, %.4f, %.4f]", v.x(), v.y(), v.z());
  return buf;
}

cv::Mat annotate(const examples::BimanualRig& r, const std::string& label) {
  cv::Mat img = r.robot.latestFrame(robot::Eye::right).image.clone();
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.2f s  %s", r.process->now(), label.c_str());
  examples::outlinedText(img, buf, cv::Point(4, img.rows - 6), 0.35 * img.cols / 160.0, 2, cv::LINE_8);
  return img;
}

int run(const Options& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const examples::OutputDir out(opt.out);
  examples::BimanualSetup setup;
  setup.image_width = opt.size.width;
  setup.realistic_calibration = !opt.perfect_calibration;
  examples::BimanualRig r(setup);
  std::ofstream trace = out.open("trace.jsonl");
  r.process->setTraceSink(&trace);
  std::ofstream log = out.open("log.jsonl");
  std::vector<std::string> pngs;
  auto snapshot = [&](const std::string& tag, const std::string& label) {
    const std::string name = "right_eye_" + tag + ".png";
    examples::writeImage(out.file(name), annotate(r, label));
    pngs.push_back(name);
  };
  int cycle = 0;
  r.after_cycle = [&] {
    if (++cycle % 10 != 0) return;
    const skills::BimanualServoStatus& s = r.servo->lastStatus();
    log << "{\"t\": " << examples::fixed(r.process->now(), 2) << ", \"stage\": \""
        << slate::toString(r.fixture->stage()) << "\", \"servo\": \"" << skills::toString(s.phase)
        << "\", \"width\": " << examples::fixed(s.width, 4) << ", \"heading\": " << examples::fixed(s.heading, 3)
        << ", \"person\": " << (s.person ? "true" : "false") << ", \"box_W\": " << vec(s.box_W)
        << ", \"target_W\": " << vec(s.target_W) << ", \"f_b\": " << examples::fixed(s.resultant, 2)
        << ", \"t_b\": " << examples::fixed(s.interaction, 2) << ", \"m_b\": " << examples::fixed(s.moment, 3)
        << ", \"place\": \"" << skills::toString(r.fixture->place().phase()) << "\", \"true_box_W\": " << vec(r.boxW())
        << "}\n";
  };

  snapshot("start", "start");
  const bool held = r.untilHolding(25.0);
  double held_at = r.process->now(), displaced = 0.0, off = 0.0;
  bool kept = false, placed = false;
  Vec3 rest = Vec3::Zero(), after = Vec3::Zero(), left_at = Vec3::Zero();
  if (held) {
    snapshot("holding", "holding");
    r.runUntil(opt.hold, [] { return false; });
    rest = r.boxW();
    const Vec3 grasp = r.boxFromPalms();
    sim::PersonAction pull;
    pull.type = sim::PersonAction::Type::displace_object;
    pull.object = "box";
    pull.distance = opt.pull;
    pull.stiffness = 1000.0;
    pull.duration = 2.0;
    r.robot.person().enqueue(pull);
    r.runUntil(6.0, [&] {
      const double d = (r.boxW() - rest).norm();
      if (d > displaced) {
        displaced = d;
        if (d > 0.1 && pngs.size() < 3) snapshot("pulled", "pulled");
      }
      off = std::max(off, (r.boxFromPalms() - grasp).norm());
      return false;
    });
    r.runUntil(opt.hold, [] { return false; });
    after = r.boxW();
    kept = r.fixture->stage() == slate::Stage::success && r.fixture->attempts() == 1;
    r.requestLower(true);
    r.runUntil(20.0, [&] { return r.fixture->outcome() != skills::BimanualOutcome::none; });
    placed = r.fixture->outcome() == skills::BimanualOutcome::placed;
    r.hold->set(false);
    r.requestLower(false);
    left_at = r.boxW();
    r.runUntil(2.0, [] { return false; });
    snapshot("end", std::string("end: ") + skills::toString(r.fixture->outcome()));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const Iso3 T_box = r.robot.objectPose("box");
  const double table_z = r.robot.scenario().table.position.z() + 0.5 * r.robot.scenario().findObject("box")->size.z();
  // on the table, upright, and still while the arms retract
  const bool on_table = std::abs(T_box.translation().z() - table_z) < 0.01 && T_box.linear()(2, 2) > 0.98 &&
                        (T_box.translation() - left_at).norm() < 0.05;
  const bool success = held && kept && placed && on_table;

  std::ofstream md = out.open("report.md");
  md << "# BimanualFixture on the simulated Domo: hold the box, keep it through a pull, put it on the table\n\n"
     << "`domo_bimanual_fixture` (examples/bimanual_fixture.cpp), eye images " << r.robot.eyeIntrinsics().width << "x"
     << r.robot.eyeIntrinsics().height << ", " << (opt.perfect_calibration ? "perfect" : "realistic")
     << " camera calibration, " << examples::fixed(r.process->now(), 1) << " s simulated in "
     << examples::fixed(wall, 1) << " s of wall time.\n\n"
     << "**Result: " << (success ? "success" : "no success") << "** — BimanualFixture "
     << skills::toString(r.fixture->outcome()) << "; the box is " << (on_table ? "" : "not ")
     << "on the table, upright and left there while the arms retract, at the end.\n\n"
     << "The box was put between the palms of the cue posture by the fixture (pressed 1 cm into the right "
        "palm and held there until BimanualServo held it, for the person's hand); the rest came from the measured "
        "joints and torques and the face PersonDetect "
        "found. The true box pose only scores.\n\n"
     << "| what | value |\n|---|---|\n"
     << "| held (Success, fixture let go) | " << (held ? examples::fixed(held_at, 2) + " s" : "—") << " |\n"
     << "| box contact felt on the " << body::sideName(r.fixture->contactSide()) << " arm | "
     << (r.fixture->contactTime() >= 0 ? examples::fixed(r.fixture->contactTime(), 2) + " s" : "—") << " |\n"
     << "| the person's pull (grip moved toward them, 1000 N/m) | " << examples::fixed(1000 * opt.pull, 0)
     << " mm, held 2 s |\n"
     << "| largest displacement of the box | " << examples::fixed(1000 * displaced, 0) << " mm |\n"
     << "| largest slip of the box in the palms | " << examples::fixed(1000 * off, 0) << " mm |\n"
     << "| box from its rest position after the pull | " << examples::fixed(1000 * (after - rest).norm(), 0)
     << " mm |\n"
     << "| kept through the pull (same grasp) | " << (kept ? "yes" : "no") << " |\n"
     << "| surface felt by BimanualPlace | "
     << (r.fixture->place().contactTime() >= 0 ? examples::fixed(r.fixture->place().contactTime(), 2) + " s" : "—")
     << " |\n"
     << "| the box moved on the table while the arms retracted | "
     << examples::fixed(1000 * (T_box.translation() - left_at).norm(), 0) << " mm |\n"
     << "| box height at the end (table: " << examples::fixed(table_z, 3) << " m) | "
     << examples::fixed(T_box.translation().z(), 3) << " m |\n\n"
     << "## Pictures\n\n";
  for (const std::string& p : pngs) md << "![" << p << "](" << p << ")\n";
  md << "\nFiles: `log.jsonl` (every 100 ms), `trace.jsonl` (Slate's trace).\n";
  std::printf("%s: %s (BimanualFixture %s, pulled %.0f mm), %.1f s wall\n", opt.out.c_str(),
              success ? "success" : "no success", skills::toString(r.fixture->outcome()), 1000 * displaced, wall);
  return success ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"BimanualFixture (thesis §10.2) on the simulated Domo: hold a box between the palms near the person.",
               "domo_bimanual_fixture"};
  app.add_option("--out", opt.out, "output folder (log, trace, pictures, report)")->required();
  examples::addEyeSize(app, opt.size);
  app.add_option("--pull", opt.pull, "how far the person's grip pulls the box toward them, m")
      ->check(CLI::Range(0.0, 0.3))
      ->capture_default_str();
  app.add_option("--hold", opt.hold, "s the box is held before the pull and before the lower request")
      ->check(CLI::Range(0.5, 30.0))
      ->capture_default_str();
  app.add_flag("--perfect-calibration", opt.perfect_calibration,
               "the robot knows its cameras exactly (default: the realistic calibration error)");
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_bimanual_fixture", [&] { return run(opt); });
}
