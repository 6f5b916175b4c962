// domo_give_and_take: the Give and Take experiment of thesis §8.3.1 (Fig. 8-10 - 8-12) on the
// simulated Domo, with the thesis's results beside ours; writes docs/experiments/give_and_take.md
// and give_and_take.png.
//
// "In a single trial, the robot reaches to the subject using AssistedGrasp with the hand open in a
// power-grasp preshape. The subject places the box in the robot's hand and the robot grasps the box
// ... In the first case, the robot reaches towards the person, bringing the box just in front of and
// above the table edge nearest the subject. It says the word 'Done' and pauses for one second. It then
// releases its grasp, dropping the box onto the table, and retracts its arm. In the second case ...
// it reaches just past the table edge. Unless the subject takes the box from the robot, it falls to
// the floor. ... Six trials are performed with each subject." The wrist rotations are
// [0, −45, 90, 0, −45, 90]°; the grasp alignment error is the angle between the box's longest edge and
// the power-grasp axis, averaged over the 500 ms before the grasp; the take-back rate counts the trials
// in which the subject took the box back.
//
// Here: 10 simulated subjects (SimPerson with seeds 1-10); for subjects 1-5 the box is released over
// the table, for 6-10 where it would fall to the floor. Each trial: AssistedGrasp with the trial's wrist
// roll (PersonReach's ReachOrientation input), then AssistedGive with a 1 s pause before the release
// (its offer timeout: "says 'Done' and pauses for one second"). The grasp axis of libdomo's hand is the
// palm's width axis (the axis of a cylinder in a power grasp, docs/sim.md), where the thesis's {H} had
// z_H. Inspecting the box at the cameras is left out.
//
//   domo_give_and_take [--subjects 10] [--pause 1.0] [--report docs/experiments]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/perception_runner.hpp"
#include "domo/slate/process.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"

using namespace domo;

namespace {

constexpr double kDeg = M_PI / 180.0;
const double kWristDeg[6] = {0.0, -45.0, 90.0, 0.0, -45.0, 90.0};  // §8.3.1

/// Writes the wrist angles PersonReach uses (the "external module" of §8.2).
class Experimenter final : public slate::Module {
 public:
  Experimenter(slate::Process& p, slate::Wire<skills::ReachOrientation>& wire)
      : Module(p, "Experimenter"), out_(writes(wire)) {
    addThread("orientation", 10, [this] { out_.write(orientation_); });
  }
  void setWristRoll(double rad) noexcept { orientation_ = skills::ReachOrientation{true, Vec2(rad, 0.0)}; }

 private:
  slate::Writer<skills::ReachOrientation> out_;
  skills::ReachOrientation orientation_;
};

struct Trial {
  int subject = 0, trial = 0;
  double wrist_deg = 0.0;
  double axis_gravity_deg = 0.0;  // angle between the grasp axis and gravity at the grasp
  double alignment_deg = -1.0;    // mean over the 500 ms before the grasp (−1: no grasp)
  bool grasped = false, taken_back = false, released = false;
  int cues = 0;
  std::string trigger;
};

std::string scenarioJson(int subject, bool over_table) {
  std::ostringstream js;
  js << R"({"name": "give_and_take", "seed": )" << subject << R"(, "duration": 200,)"
     << R"("table": {"position": [)" << (over_table ? 0.55 : 0.95) << R"(, 0.0, -0.15], "size": [0.6, 1.4]},)"
     << R"("shelf": {"enabled": false},)"
     << R"("objects": [{"name": "box", "kind": "box", "size": [0.085, 0.06, 0.2], "mass": 0.2, "held_by": "person_right"}],)"
     << R"("person": {"position": [1.1, -0.15, 0.0], "script": []}, "lighting": "day", "background": {"clutter": true, "seed": 3}})";
  return js.str();
}

double alignment(const sim::SimRobot& r) {
  const Vec3 grasp_axis = r.bodyPose("right_palm").rotation().col(0);  // the palm's width axis
  const Vec3 box_axis = r.objectPose("box").rotation().col(2);         // b_W: the box's longest edge
  return std::acos(std::min(1.0, std::abs(grasp_axis.dot(box_axis)))) / kDeg;
}

std::vector<Trial> runSubject(int subject, bool over_table, double pause) {
  sim::SimParams sp;
  sp.image_width = 160;
  sp.image_height = 120;
  sp.camera_rate_hz = 10.0;
  sim::SimRobot robot(sim::parseScenario(scenarioJson(subject, over_table), "give_and_take"), sp);
  const kinematics::BodyKit kit(robot.robotModel());
  SteppedClock clock;
  clock.attach(robot);
  slate::ProcessParams pp;
  pp.trace_capacity = 0;
  slate::Process process(clock, pp);
  robot::RobotBridge bridge(process, robot);
  skills::LatestValue<skills::PersonPercept> percepts;
  skills::CooperativeSkillsParams params;
  params.assisted_give.offer_timeout = pause;  // "It says the word 'Done' and pauses for one second"
  skills::CooperativeSkills s = skills::CooperativeSkills::declare(process, bridge, kit, percepts, params);
  auto& take = process.add<skills::TaskRequest>("TakeRequest", *s.task, *s.assisted_grasp);
  auto& give = process.add<skills::TaskRequest>("GiveRequest", *s.task, *s.assisted_give);
  auto& experimenter = process.add<Experimenter>(*s.reach_orientation);
  skills::PersonDetectorParams dp;
  dp.ses_origin_W = skills::egoSphereOrigin(robot.robotModel());
  dp.seed = std::uint64_t(subject);
  skills::PersonDetector detector(dp);
  skills::PerceptionRunner perception(robot, detector, percepts);
  process.start();
  auto step = [&] { skills::runWithPerception(process, perception, 0.01); };
  auto runFor = [&](double sec) {
    for (int i = 0; i < int(std::lround(sec * 100)); ++i) step();
  };

  std::vector<Trial> out;
  for (int k = 0; k < 6; ++k) {
    Trial tr;
    tr.subject = subject;
    tr.trial = k + 1;
    tr.wrist_deg = kWristDeg[k];
    experimenter.setWristRoll(kWristDeg[k] * kDeg);
    if (robot.person().holding(0) != "box") {  // the box fell last time: the person picks it up
      sim::PersonAction pick;
      pick.type = sim::PersonAction::Type::pick_up;
      pick.object = "box";
      robot.person().enqueue(pick);
      for (int i = 0; i < 800 && robot.person().holding(0) != "box"; ++i) step();
    }
    sim::PersonAction hand;
    hand.type = sim::PersonAction::Type::hand_over;
    hand.object = "box";
    hand.timeout = 30.0;
    robot.person().enqueue(hand);
    // AssistedGrasp: the alignment error over the 500 ms before the grasp.
    take.set(true);
    const std::uint64_t cues0 = s.assisted_grasp->totalCues();
    std::uint64_t cues_seen = cues0;
    const std::uint64_t successes0 = s.assisted_grasp->successes(), failures0 = s.assisted_grasp->failures();
    std::deque<double> last;
    bool froze = false;
    for (int i = 0; i < 4000; ++i) {
      step();
      last.push_back(alignment(robot));
      if (last.size() > 50) last.pop_front();  // the last 500 ms
      if (!froze && s.assisted_grasp->stage() == slate::Stage::control) {
        froze = true;  // the grasp is being formed: the 500 ms before it
        tr.alignment_deg = std::accumulate(last.begin(), last.end(), 0.0) / double(last.size());
        tr.axis_gravity_deg = std::acos(std::abs(robot.bodyPose("right_palm").rotation().col(0).z())) / kDeg;
        tr.trigger = s.assisted_grasp->lastTrigger() == skills::HandOverTrigger::contact ? "contact" : "offer timeout";
      }
      if (s.assisted_grasp->successes() > successes0 || s.assisted_grasp->failures() > failures0) break;
      // A re-cue (§8.2.1: the robot reaches out again) is answered: the subject picks the box up if it
      // fell and hands it over again.
      if (s.assisted_grasp->totalCues() > cues_seen && robot.person().idle()) {
        cues_seen = s.assisted_grasp->totalCues();
        if (robot.person().holding(0) != "box") {
          sim::PersonAction pick;
          pick.type = sim::PersonAction::Type::pick_up;
          pick.object = "box";
          robot.person().enqueue(pick);
        }
        robot.person().enqueue(hand);
      }
    }
    take.set(false);
    tr.grasped = s.grasp->output().value().grasped;
    tr.cues = int(s.assisted_grasp->totalCues() - cues0);
    runFor(1.5);  // RetractArm brings the box back
    if (!tr.grasped || !s.grasp->output().value().grasped) {
      out.push_back(tr);
      robot.person().clear();
      continue;
    }
    // AssistedGive: offer, pause, release; did the person take it back?
    sim::PersonAction back;
    back.type = sim::PersonAction::Type::take_back;
    back.object = "box";
    back.timeout = pause + 6.0;
    robot.person().enqueue(back);
    give.set(true);
    const std::uint64_t gave = s.assisted_give->successes();
    double release_z = 1e9;
    bool dropped = false;
    for (int i = 0; i < 2500 && s.assisted_give->successes() == gave; ++i) {
      step();
      if (s.assisted_give->stage() == slate::Stage::control && release_z > 1e8)
        release_z = robot.objectPose("box").translation().z();
      if (release_z < 1e8 && robot.objectPose("box").translation().z() < release_z - 0.1) dropped = true;
    }
    give.set(false);
    tr.released = s.assisted_give->successes() > gave;
    for (int i = 0; i < 300; ++i) {
      step();
      if (release_z < 1e8 && robot.objectPose("box").translation().z() < release_z - 0.1) dropped = true;
    }
    tr.taken_back = tr.released && !dropped && robot.person().holding(0) == "box";
    out.push_back(tr);
    robot.person().clear();
    runFor(2.0);  // "The robot pauses ... and then initiates the next trial" (5 s in the thesis; shortened)
    std::fprintf(stderr, "subject %d trial %d: wrist %+.0f deg, alignment %.1f deg, %s, %s\n", subject, k + 1,
                 tr.wrist_deg, tr.alignment_deg, tr.grasped ? "grasped" : "no grasp",
                 tr.taken_back ? "taken back" : "not taken back");
  }
  return out;
}

void drawFigure(const std::vector<std::vector<Trial>>& subjects, const std::filesystem::path& path) {
  const int W = 900, H = 420;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect left(60, 30, 480, 330), right(620, 30, 250, 330);
  cv::rectangle(img, left, cv::Scalar(0, 0, 0));
  cv::rectangle(img, right, cv::Scalar(0, 0, 0));
  const int n = int(subjects.size());
  auto ly = [&](double deg) { return left.y + left.height - int(deg / 60.0 * left.height); };
  for (double d : {8.9})
    cv::line(img, cv::Point(left.x, ly(d)), cv::Point(left.x + left.width, ly(d)), cv::Scalar(0, 0, 220), 1);
  for (int v = 0; v <= 60; v += 10) {
    cv::putText(img, std::to_string(v), cv::Point(left.x - 28, ly(v) + 5), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0));
  }
  for (int s = 0; s < n; ++s) {
    std::vector<double> e;
    int taken = 0;
    for (const Trial& t : subjects[std::size_t(s)]) {
      if (t.alignment_deg >= 0.0) e.push_back(t.alignment_deg);
      taken += t.taken_back;
    }
    const int x = left.x + int((s + 0.5) * left.width / std::max(1, n));
    if (!e.empty()) {
      const double m = std::accumulate(e.begin(), e.end(), 0.0) / double(e.size());
      double var = 0.0;
      for (double v : e) var += (v - m) * (v - m);
      const double sd = std::sqrt(var / double(e.size()));
      const cv::Scalar c = s < n / 2 ? cv::Scalar(0, 0, 200) : cv::Scalar(0, 0, 0);
      cv::line(img, cv::Point(x, ly(m - sd)), cv::Point(x, ly(m + sd)), c, 2);
      cv::circle(img, cv::Point(x, ly(m)), 4, c, cv::FILLED);
      for (double v : e) cv::circle(img, cv::Point(x + 8, ly(v)), 2, cv::Scalar(150, 150, 150), cv::FILLED);
    }
    cv::putText(img, std::to_string(s + 1), cv::Point(x - 4, left.y + left.height + 16), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0));
    const int xr = right.x + int((s + 0.5) * right.width / std::max(1, n));
    const int h = int(taken / 6.0 * right.height);
    cv::rectangle(img, cv::Point(xr - 8, right.y + right.height - h), cv::Point(xr + 8, right.y + right.height),
                  s < n / 2 ? cv::Scalar(0, 0, 200) : cv::Scalar(0, 0, 0), cv::FILLED);
    cv::putText(img, std::to_string(s + 1), cv::Point(xr - 4, right.y + right.height + 16), cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(0, 0, 0));
  }
  cv::putText(img, "grasp alignment error (deg), mean +/- sd per subject; red line: 8.9 deg", cv::Point(left.x, 20),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  for (int v = 0; v <= 6; v += 2) {
    cv::putText(img, std::to_string(v),
                cv::Point(right.x - 16, right.y + right.height - int(v / 6.0 * right.height) + 5),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
  }
  cv::putText(img, "trials taken back (of 6)", cv::Point(right.x, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0));
  cv::putText(img, "subject (red: released over the table, black: over the floor)", cv::Point(left.x, H - 15),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  examples::writeImage(path, img);
}

}  // namespace

int runExperiment(int subjects, double pause, const std::string& report_dir);

int main(int argc, char** argv) {
  int subjects = 10;
  double pause = 1.0;
  std::string report = DOMO_SOURCE_DATA_DIR "/../docs/experiments";
  CLI::App app{
      "The Give and Take experiment of thesis §8.3.1 on the simulated Domo: writes give_and_take.md and "
      "give_and_take.png into the report folder.",
      "domo_give_and_take"};
  app.add_option("--subjects", subjects, "simulated subjects")
      ->check(examples::wholeWithin(1, 40))
      ->capture_default_str();
  app.add_option("--pause", pause, "AssistedGive's pause before the release, s")
      ->check(examples::within(0.0, 30.0))
      ->capture_default_str();
  app.add_option("--report", report, "report folder")->capture_default_str();
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_give_and_take", [&] { return runExperiment(subjects, pause, report); });
}

int runExperiment(int subjects, double pause, const std::string& report_dir) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<std::vector<Trial>> all;
  for (int k = 1; k <= subjects; ++k) all.push_back(runSubject(k, k <= (subjects + 1) / 2, pause));
  // The same protocol with a 3 s pause for one subject of each group: how long the scripted person needs.
  std::vector<std::vector<Trial>> slow;
  slow.push_back(runSubject(1, true, 3.0));
  slow.push_back(runSubject(subjects, false, 3.0));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  const examples::OutputDir report(report_dir);
  drawFigure(all, report.file("give_and_take.png"));
  std::ofstream md = report.open("give_and_take.md");
  md << "# The Give and Take experiment on the simulated Domo (thesis §8.3.1, Fig. 8-10 - 8-12)\n\n"
     << "Written by `domo_give_and_take --subjects " << subjects << " --pause " << pause
     << "` (examples/give_and_take.cpp) in " << int(wall) << " s. " << subjects
     << " simulated subjects (the scripted SimPerson with seeds 1-" << subjects << "), six trials each with the wrist "
     << "rotations [0, −45, 90, 0, −45, 90]°; for subjects 1-" << (subjects + 1) / 2 << " the box (60 × 85 × 200 mm, "
     << "as in the thesis) is released over the table, for the others where it falls to the floor (the thesis's "
     << "incentive). AssistedGrasp takes the box, AssistedGive offers it back, pauses " << pause
     << " s (\"says the word 'Done' and pauses for one second\") and releases it. The thesis sets the wrist so "
     << "that the power-grasp axis makes those angles with gravity; here they are PersonReach's wrist-roll inputs, and "
     << "the angle the grasp axis actually made with gravity at the grasp is in the table (PersonReach also pitches "
        "the "
     << "hand toward the person).\n\n"
     << "![results](give_and_take.png)\n\n"
     << "| subject | trial | wrist (°) | grasp axis to gravity (°) | alignment error (°) | grasp trigger | re-cues | "
        "grasped | taken back |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<double> errors;
  int taken_table = 0, taken_floor = 0, trials_table = 0, trials_floor = 0, grasped = 0, total = 0;
  for (const auto& sub : all) {
    for (const Trial& t : sub) {
      char buf[256];
      std::snprintf(
          buf, sizeof buf, "| %d | %d | %+.0f | %.0f | %s | %s | %d | %s | %s |\n", t.subject, t.trial, t.wrist_deg,
          t.axis_gravity_deg,
          t.alignment_deg >= 0 ? (std::to_string(std::lround(t.alignment_deg * 10) / 10.0).substr(0, 4)).c_str() : "—",
          t.trigger.empty() ? "—" : t.trigger.c_str(), t.cues, t.grasped ? "yes" : "no", t.taken_back ? "yes" : "no");
      md << buf;
      if (t.alignment_deg >= 0.0) errors.push_back(t.alignment_deg);
      ++total;
      grasped += t.grasped;
      const bool table = t.subject <= (subjects + 1) / 2;
      (table ? trials_table : trials_floor) += 1;
      (table ? taken_table : taken_floor) += t.taken_back;
    }
  }
  const double mean = errors.empty() ? 0.0 : std::accumulate(errors.begin(), errors.end(), 0.0) / double(errors.size());
  int slow_taken = 0, slow_total = 0;
  for (const auto& sub : slow) {
    for (const Trial& t : sub) {
      slow_taken += t.taken_back;
      slow_total += t.released;
    }
  }
  char buf[1600];
  std::snprintf(
      buf, sizeof buf,
      "\n## Results beside the thesis's\n\n"
      "| measure | thesis (10 people) | simulation |\n|---|---|---|\n"
      "| mean grasp alignment error | \"near the average error achieved by the author\" (8.9° when deliberately "
      "aligned; 0-60° uniform when the box is turned freely in the hand) | %.1f° over %zu grasps |\n"
      "| grasps formed | every trial | %d of %d trials |\n"
      "| take-back, released over the table | most trials (subjects 1-5) | %d of %d trials |\n"
      "| take-back, released over the floor (incentive) | more than over the table: \"nearly all subjects took "
      "the box back, particularly when the additional incentive was included\" | %d of %d trials |\n"
      "| take-back with a 3 s pause (two subjects) | — | %d of %d trials |\n\n",
      mean, errors.size(), grasped, total, taken_table, trials_table, taken_floor, trials_floor, slow_taken,
      slow_total);
  md << buf
     << "**Reading the numbers.** The alignment error measures how the box was presented to the hand, through "
        "the whole pipeline (PersonReach's wrist rotation, the person's placement, the power grasp). The simulated "
        "person "
        "aligns the box with the hand and then turns it by an error drawn from N(0, 9°) (docs/sim.md, modelled on this "
        "very "
        "experiment), so the mean is expected near 9° · √(2/π) ≈ 7.2° plus what the hand's settling adds: the "
        "simulation "
        "reproduces the thesis's finding by construction, whatever the wrist rotation, and cannot test whether people "
        "adapt. The take-back rate is decided here by timing, not by motivation: the scripted person grips an offered "
        "object only once the hand has been still for 0.5 s and then needs about 1.2 s to reach it, so with the "
        "thesis's "
        "one-second pause the release often comes first, over the table or over the floor alike; the 3 s row shows the "
        "same person taking the box when given the time. The incentive question is about people; a scripted person has "
        "no incentive to model. Each failed hand-over is answered as the thesis's subjects answered a re-cue (the "
        "person "
        "picks the box up if it fell and hands it over again); the re-cue column counts them.\n";
  std::printf("mean alignment %.1f deg over %zu grasps; take-back table %d/%d floor %d/%d (3 s pause %d/%d); %.0f s\n",
              mean, errors.size(), taken_table, trials_table, taken_floor, trials_floor, slow_taken, slow_total, wall);
  return 0;
}
