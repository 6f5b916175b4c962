// domo_give_and_take: the Give and Take experiment of thesis §8.3.1 (Fig. 8-10 - 8-12) as a simulated
// person can test it: the robot's tolerance of how an object is handed to it. Writes
// docs/experiments/give_and_take.md, give_and_take.png and the per-trial records give_and_take.jsonl.
//
// The thesis asks three questions of people (do they match the box to the hand's orientation, do
// they read the reach, "Done" and pause as a cue to take the box back, does a drop incentive make
// them more willing); a scripted person answers them by its script, so they are listed in the report,
// not measured. What the simulation can measure is the robot's side: each trial sets the wrist so
// that the power-grasp axis makes one of the thesis's angles with gravity ([0°, −45°, 90°]), the
// person presents the box with an exact orientation error (swept 0-40°) and presses it into the palm;
// AssistedGrasp waits for ContactDetect, grasps, and AssistedGive offers the box back and lets go
// when ContactDetect feels the person pull. Per trial: what triggered the grasp, whether it held,
// the alignment of the box with the grasp axis before and after the grasp, the grasp axis's angle to
// gravity reached (the simulator's palm pose, and the robot's own from the forward kinematics of its
// measured joints), and what released the box.
//
//   domo_give_and_take [--reps 2] [--jobs 2] [--shard i/n] [--records FILE] [--from FILE...]
//                      [--pause S] [--report docs/experiments]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/perception_runner.hpp"
#include "domo/slate/process.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/text.hpp"
#include "support/records.hpp"
#include "support/trials.hpp"

using namespace domo;
using json = nlohmann::json;

namespace {

constexpr double kDeg = M_PI / 180.0;
const double kAxisDeg[3] = {0.0, -45.0, 90.0};                     // §8.3.1's grasp-axis angles to gravity
const double kPresentationDeg[5] = {0.0, 10.0, 20.0, 30.0, 40.0};  // the person's presentation error

struct TrialSpec {
  double axis_deg = 0.0;
  double presentation_deg = 0.0;
  int rep = 1;
  std::uint64_t seed = 1;
};

std::vector<TrialSpec> plan(int reps) {
  std::vector<TrialSpec> out;
  for (double a : kAxisDeg) {
    for (double p : kPresentationDeg) {
      for (int r = 1; r <= reps; ++r) out.push_back({a, p, r, std::uint64_t(1000 + out.size())});
    }
  }
  return out;
}

/// Writes the grasp-axis request PersonReach takes (the "external module" of §8.2).
class Experimenter final : public slate::Module {
 public:
  Experimenter(slate::Process& p, slate::Wire<skills::ReachOrientation>& wire, double axis_rad)
      : Module(p, "Experimenter"), out_(writes(wire)) {
    orientation_.valid = orientation_.by_grasp_axis = true;
    orientation_.grasp_axis_to_gravity = axis_rad;
    addThread("orientation", 10, [this] { out_.write(orientation_); });
  }

 private:
  slate::Writer<skills::ReachOrientation> out_;
  skills::ReachOrientation orientation_;
};

std::string scenarioJson(std::uint64_t seed) {
  std::ostringstream js;
  js << R"({"name": "give_and_take", "seed": )" << seed << R"(, "duration": 200,)"
     << R"("table": {"position": [0.6, 0.0, -0.32], "size": [0.6, 1.4]}, "shelf": {"enabled": false},)"
     << R"("objects": [{"name": "box", "kind": "box", "size": [0.085, 0.06, 0.2], "mass": 0.2, "held_by": "person_right"}],)"
     << R"("person": {"position": [1.1, -0.15, 0.0], "script": []}, "lighting": "day", "background": {"clutter": true, "seed": 3}})";
  return js.str();
}

// Scoring from the simulator's truth (never an input of the robot).
Mat3 truePalmHand(const sim::SimRobot& r) {
  // {H} in the palm link: x_H = palm y (the normal), y_H = palm x (the grasp axis), z_H = −palm z.
  const Mat3 R = r.bodyPose("right_palm").rotation();
  Mat3 H;
  H.col(0) = R.col(1);
  H.col(1) = R.col(0);
  H.col(2) = -R.col(2);
  return H;
}
double alignmentDeg(const sim::SimRobot& r) {
  const Vec3 grasp_axis = r.bodyPose("right_palm").rotation().col(0);
  const Vec3 box_axis = r.objectPose("box").rotation().col(2);  // b_W: the box's longest edge
  return std::acos(std::min(1.0, std::abs(grasp_axis.dot(box_axis)))) / kDeg;
}

const char* triggerName(skills::HandOverTrigger t) {
  return t == skills::HandOverTrigger::contact
             ? "contact"
             : (t == skills::HandOverTrigger::offer_timeout ? "offer timeout" : "none");
}

json runTrial(const TrialSpec& spec, double pause) {
  sim::SimParams sp;
  sp.image_width = 160;
  sp.image_height = 120;
  sp.camera_rate_hz = 10.0;
  sp.calibration = sim::CalibrationError::realistic();  // the robot's cameras are calibrated as well as real ones
  sp.calibration.seed = spec.seed;
  sim::SimRobot robot(sim::parseScenario(scenarioJson(spec.seed), "give_and_take"), sp);
  const kinematics::BodyKit kit(robot.robotModel());
  SteppedClock clock;
  clock.attach(robot);
  slate::ProcessParams pp;
  pp.trace_capacity = 0;
  slate::Process process(clock, pp);
  robot::RobotBridge bridge(process, robot);
  skills::LatestValue<skills::PersonPercept> percepts;
  skills::CooperativeSkillsParams params;
  params.assisted_give.offer_timeout = pause;  // < 0: AssistedGive's own default, wait for the pull
  skills::CooperativeSkills s = skills::CooperativeSkills::declare(process, bridge, kit, percepts, params);
  auto& take = process.add<skills::TaskRequest>("TakeRequest", *s.task, *s.assisted_grasp);
  auto& give = process.add<skills::TaskRequest>("GiveRequest", *s.task, *s.assisted_give);
  process.add<Experimenter>(*s.reach_orientation, spec.axis_deg * kDeg);
  skills::PersonDetectorParams dp;
  dp.ses_origin_W = skills::egoSphereOrigin(robot.robotModel());
  dp.seed = spec.seed;
  skills::PersonDetector detector(dp);
  skills::PerceptionRunner perception(robot, detector, percepts);
  process.start();
  auto step = [&] { skills::runWithPerception(process, perception, 0.01); };
  auto runFor = [&](double sec) {
    for (int i = 0; i < int(std::lround(sec * 100)); ++i) step();
  };
  auto measuredArm = [&] {
    body::ArmModel::ArmVec q;
    for (int i = 0; i < 6; ++i) q[i] = robot.measurements()[body::armBegin(body::Side::right) + std::size_t(i)].angle;
    return q;
  };

  json rec = {{"axis_target_deg", spec.axis_deg},
              {"presentation_deg", spec.presentation_deg},
              {"rep", spec.rep},
              {"seed", spec.seed}};
  sim::PersonAction hand;
  hand.type = sim::PersonAction::Type::hand_over;
  hand.object = "box";
  hand.timeout = 30.0;
  hand.presentation_error_deg = spec.presentation_deg;
  robot.person().enqueue(hand);
  take.set(true);
  std::deque<double> last;
  bool froze = false;
  std::uint64_t cues_seen = 0;
  for (int i = 0; i < 4500; ++i) {
    step();
    last.push_back(alignmentDeg(robot));
    if (last.size() > 50) last.pop_front();  // the 500 ms before the grasp (§8.3.1)
    if (!froze && s.assisted_grasp->stage() == slate::Stage::control) {
      froze = true;
      rec["presented_alignment_deg"] = std::accumulate(last.begin(), last.end(), 0.0) / double(last.size());
      rec["axis_reached_deg"] = skills::graspAxisToGravity(truePalmHand(robot)) / kDeg;
      rec["axis_robot_deg"] =
          skills::graspAxisToGravity(kit.arm(body::Side::right).arm().handPose(measuredArm()).rotation()) / kDeg;
      rec["trigger"] = triggerName(s.assisted_grasp->lastTrigger());
      rec["detector"] = s.contact->output().value().source == learning::ContactSource::motion ? "motion" : "force";
      rec["time_to_grasp"] = process.now();
      rec["press_peak_n"] = robot.person().lastPressPeak();
      rec["press_felt_n"] = robot.person().lastPressApplied();
      // What the robot felt (scored from the truth): the person's press, the box touching the hand
      // before the press (e.g. on the way in), or nothing touching the hand (a false alarm).
      rec["cause"] = robot.person().lastPressApplied() > 0.5
                         ? "press"
                         : (robot.objectInHand("box", body::Side::right, 1) ? "touch before the press" : "nothing");
    }
    if (s.assisted_grasp->successes() > 0 || s.assisted_grasp->failures() > 0) break;
    // A re-cue is answered as the thesis's subjects answered one: the box picked up if it fell, and
    // handed over again.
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
  rec["cues"] = s.assisted_grasp->totalCues();
  rec["grasp_succeeded"] = s.assisted_grasp->successes() > 0;
  if (!froze) rec["trigger"] = "none";
  take.set(false);
  runFor(0.5);
  rec["final_alignment_deg"] = alignmentDeg(robot);
  const bool held = s.grasp->output().value().grasped && robot.objectInHand("box", body::Side::right);
  rec["held"] = held;
  runFor(1.0);  // RetractArm brings the box back
  if (!held || !robot.objectInHand("box", body::Side::right)) {
    rec["released"] = false;
    return rec;
  }
  // AssistedGive: offer the box back; the person takes hold and pulls.
  sim::PersonAction back;
  back.type = sim::PersonAction::Type::take_back;
  back.object = "box";
  back.timeout = 15.0;
  robot.person().enqueue(back);
  give.set(true);
  for (int i = 0; i < 2000 && s.assisted_give->successes() == 0 && s.assisted_give->failures() == 0; ++i) step();
  give.set(false);
  rec["released"] = s.assisted_give->successes() > 0;
  rec["release_trigger"] = triggerName(s.assisted_give->lastTrigger());
  rec["pull_peak_n"] = robot.person().lastPressPeak();
  runFor(1.0);
  rec["person_has_box"] = robot.person().holding(0) == "box";
  return rec;
}

// --- the report, from the records --------------------------------------------------------------------

struct Cell {
  int n = 0, grasped = 0, contact = 0, held = 0, cues = 0;
  std::vector<double> presented, final_alignment;
};

double mean(const std::vector<double>& v) {
  return v.empty() ? NAN : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}
double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1));
}
std::string num(double v, int digits = 1) { return std::isfinite(v) ? examples::fixed(v, digits) : "—"; }

void drawFigure(const std::map<std::pair<double, double>, Cell>& cells, const std::filesystem::path& path) {
  const int W = 720, H = 440;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect plot(70, 40, 600, 330);
  cv::rectangle(img, plot, cv::Scalar(0, 0, 0));
  auto px = [&](double pres) { return plot.x + int(pres / 45.0 * plot.width); };
  auto py = [&](double deg) { return plot.y + plot.height - int(deg / 45.0 * plot.height); };
  for (int v = 0; v <= 45; v += 15) {
    cv::putText(img, std::to_string(v), cv::Point(plot.x - 28, py(v) + 5), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0));
    cv::putText(img, std::to_string(v), cv::Point(px(v) - 6, plot.y + plot.height + 18), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0));
  }
  cv::line(img, cv::Point(px(0), py(0)), cv::Point(px(45), py(45)), cv::Scalar(180, 180, 180), 1);  // unchanged
  const cv::Scalar colours[3] = {cv::Scalar(200, 0, 0), cv::Scalar(0, 150, 0), cv::Scalar(0, 0, 200)};
  for (int a = 0; a < 3; ++a) {
    cv::Point prev(-1, -1);
    for (double p : kPresentationDeg) {
      const auto it = cells.find({kAxisDeg[a], p});
      if (it == cells.end() || it->second.final_alignment.empty()) continue;
      const cv::Point pt(px(p) + 4 * (a - 1), py(std::min(45.0, mean(it->second.final_alignment))));
      for (double v : it->second.final_alignment)
        cv::circle(img, cv::Point(pt.x, py(std::min(45.0, v))), 2, colours[a], cv::FILLED);
      cv::circle(img, pt, 5, colours[a], 2);
      if (prev.x >= 0) cv::line(img, prev, pt, colours[a], 1);
      prev = pt;
    }
    cv::putText(img, "grasp axis " + examples::fixed(kAxisDeg[a], 0) + " deg to gravity",
                cv::Point(plot.x + 10, plot.y + 18 + 16 * a), cv::FONT_HERSHEY_SIMPLEX, 0.42, colours[a]);
  }
  cv::putText(img, "box-to-grasp-axis alignment after the grasp (deg) vs presentation error (deg)",
              cv::Point(plot.x, 25), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  cv::putText(img, "grey: alignment unchanged by the grasp", cv::Point(plot.x, H - 20), cv::FONT_HERSHEY_SIMPLEX, 0.42,
              cv::Scalar(120, 120, 120));
  examples::writeImage(path, img);
}

void writeReport(const std::vector<json>& recs, const std::string& command, double wall,
                 const examples::OutputDir& report) {
  std::map<std::pair<double, double>, Cell> cells;
  std::map<double, std::vector<double>> reached, robot_axis;
  int n = 0, grasps = 0, contact = 0, held = 0, released = 0, release_contact = 0, person_has = 0, offers = 0;
  std::vector<double> press_peak, press_felt;
  std::map<std::string, int> causes;
  for (const json& r : recs) {
    Cell& c = cells[{r.at("axis_target_deg").get<double>(), r.at("presentation_deg").get<double>()}];
    ++c.n;
    ++n;
    const bool started = r.contains("presented_alignment_deg");
    const bool g = r.at("grasp_succeeded").get<bool>();
    c.grasped += g;
    grasps += g;
    const bool by_contact = r.at("trigger").get<std::string>() == "contact";
    c.contact += by_contact;
    contact += by_contact;
    c.held += r.at("held").get<bool>();
    held += r.at("held").get<bool>();
    c.cues += r.at("cues").get<int>();
    if (started) {
      c.presented.push_back(r.at("presented_alignment_deg").get<double>());
      reached[r.at("axis_target_deg").get<double>()].push_back(r.at("axis_reached_deg").get<double>());
      robot_axis[r.at("axis_target_deg").get<double>()].push_back(r.at("axis_robot_deg").get<double>());
      press_peak.push_back(r.at("press_peak_n").get<double>());
      press_felt.push_back(r.at("press_felt_n").get<double>());
      if (r.at("trigger").get<std::string>() == "contact") ++causes[r.value("cause", "—")];
    }
    if (r.at("held").get<bool>()) c.final_alignment.push_back(r.at("final_alignment_deg").get<double>());
    if (r.contains("release_trigger")) {
      ++offers;
      released += r.at("released").get<bool>();
      release_contact += r.at("release_trigger").get<std::string>() == "contact";
      person_has += r.value("person_has_box", false);
    }
  }
  drawFigure(cells, report.file("give_and_take.png"));
  std::ofstream md = report.open("give_and_take.md");
  md << "# Give and Take on the simulated Domo: the robot's tolerance (thesis §8.3.1, Fig. 8-10 - 8-12)\n\n"
     << "Written by `" << command << "` (examples/give_and_take.cpp) from " << n
     << " trial records (`give_and_take.jsonl`, one JSON line per trial; `--from` remakes this page from them)"
     << (wall > 0 ? " in " + examples::fixed(wall, 0) + " s of wall time" : "") << ".\n\n"
     << "**What is simulated, and how.** The person is scripted (docs/sim.md): it holds the 60 × 85 × 200 mm box "
        "out, waits for the robot's open hand to be still, brings the box to the hand's grasp point with its long "
        "edge along the grasp axis turned by the trial's presentation error (exact, about a seeded random axis "
        "perpendicular to the box), presses it into the palm (a seeded peak of 2-8 N over 0.2-0.6 s, regulated on the "
        "force the hand's contacts feel) and lets go once the fingers hold it; offered the box back it takes hold and "
        "tugs (3-8 N) until the hand opens. The robot sees it through rendered 160 × 120 eye images at 10 Hz and feels "
        "it through its simulated SEA torques and joint angles; the wrist is set by PersonReach so that the "
        "power-grasp axis makes the trial's angle with gravity. The alignments, the grasp axis reached and whether the "
        "box is in the hand are scored from the simulator's truth.\n\n"
     << "![alignment after the grasp](give_and_take.png)\n\n"
     << "## The grasp axis the wrist set\n\n"
     << "| target (°) | reached, simulator (°), mean ± sd | the robot's own, FK of measured joints (°) "
        "|\n|---|---|---|\n";
  for (double a : kAxisDeg) {
    md << "| " << num(a, 0) << " | " << num(mean(reached[a])) << " ± " << num(stddev(reached[a])) << " | "
       << num(mean(robot_axis[a])) << " |\n";
  }
  md << "\n## Hand-overs by grasp axis and presentation error\n\n"
     << "| grasp axis (°) | presentation error (°) | trials | grasp triggered by contact | grasps confirmed | "
        "held after the grasp | re-cues | alignment before the grasp (°) | alignment after (°) |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, c] : cells) {
    md << "| " << num(key.first, 0) << " | " << num(key.second, 0) << " | " << c.n << " | " << c.contact << " | "
       << c.grasped << " | " << c.held << " | " << c.cues << " | " << num(mean(c.presented)) << " | "
       << num(mean(c.final_alignment)) << " |\n";
  }
  md << "\n## Results beside the thesis's\n\n| measure | thesis (10 people) | simulation |\n|---|---|---|\n"
     << "| grasps formed | every trial | " << grasps << " of " << n << " trials confirmed by GraspDetect, " << held
     << " holding the box afterwards |\n"
     << "| what started the grasp | ContactDetect (Fig. 8-8's Detect) | ContactDetect in " << contact << " of " << n
     << " trials (" << num(100.0 * contact / std::max(1, n), 0) << " %): the person's press in " << causes["press"]
     << ", the box touching the hand before the press in " << causes["touch before the press"]
     << ", nothing touching the hand (a false alarm) in " << causes["nothing"] << " |\n"
     << "| press felt at the hand | — | " << num(mean(press_felt)) << " N mean (drawn peaks " << num(mean(press_peak))
     << " N mean) |\n"
     << "| release when offered back | after a 1 s pause, or the person takes it | " << released << " of " << offers
     << " offers released, " << release_contact << " by ContactDetect feeling the pull; the person had the box in "
     << person_has << " |\n"
     << "| grasp alignment error | near the author's 8.9° when aligned deliberately; 0-60° when turned freely | the "
        "table above: the robot's tolerance to the presentation error, the person's error being set by the "
        "experiment |\n\n"
     << "**Not reproducible with a scripted person.** (1) Whether people match the box to the hand's orientation "
        "(Fig. 8-11, 8-12 left): the simulated person's presentation error is the experiment's input, so its "
        "alignment before the grasp restates it. (2) Whether people read the reach, \"Done\" and the pause as a cue "
        "to take the box back (the take-back rate, Fig. 8-12 right): the script always takes it. (3) Whether not "
        "having to pick up a dropped box is an incentive: a script has no incentive to model. These are findings "
        "about people; the thesis's numbers for them stand unchallenged here.\n\n"
     << "## Trials\n\n| axis (°) | presentation (°) | rep | trigger | detector | felt | cues | before (°) | after (°) "
        "| "
        "axis reached (°) | held | released by | person has it "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const json& r : recs) {
    md << "| " << num(r.at("axis_target_deg").get<double>(), 0) << " | "
       << num(r.at("presentation_deg").get<double>(), 0) << " | " << r.at("rep").get<int>() << " | "
       << r.at("trigger").get<std::string>() << " | " << r.value("detector", "—") << " | " << r.value("cause", "—")
       << " | " << r.at("cues").get<int>() << " | " << num(r.value("presented_alignment_deg", NAN)) << " | "
       << num(r.value("final_alignment_deg", NAN)) << " | " << num(r.value("axis_reached_deg", NAN)) << " | "
       << (r.at("held").get<bool>() ? "yes" : "no") << " | " << r.value("release_trigger", "—") << " | "
       << (r.value("person_has_box", false) ? "yes" : "no") << " |\n";
  }
  std::printf("%d trials: %d grasps (%d by contact), %d held; %d of %d offers released (%d by contact)\n", n, grasps,
              contact, held, released, offers, release_contact);
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 2;
  double pause = -1.0;
  std::string report = DOMO_SOURCE_DATA_DIR "/../docs/experiments";
  examples::TrialOptions trials;
  trials.jobs = 2;
  CLI::App app{
      "The Give and Take experiment of thesis §8.3.1 on the simulated Domo, as the robot's tolerance of the "
      "hand-over: writes give_and_take.md, give_and_take.png and give_and_take.jsonl into the report folder.",
      "domo_give_and_take"};
  app.add_option("--reps", reps, "trials per grasp axis and presentation error")
      ->check(examples::wholeWithin(1, 20))
      ->capture_default_str();
  app.add_option("--pause", pause,
                 "AssistedGive's pause before it lets go anyway (the thesis's protocol: 1 s); < 0 waits for the "
                 "person's pull")
      ->check(examples::within(-1.0, 30.0))
      ->capture_default_str();
  app.add_option("--report", report, "report folder")->capture_default_str();
  examples::addTrialOptions(app, trials);
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_give_and_take", [&] {
    const examples::OutputDir out(report);
    const std::vector<TrialSpec> specs = plan(reps);
    const examples::TrialRun run =
        examples::runOrReadTrials(trials, specs.size(), out.file("give_and_take.jsonl").string(), [&](std::size_t k) {
          json r = runTrial(specs[k], pause);
          r["trial"] = k;
          std::fprintf(stderr, "trial %zu: axis %+.0f, presentation %.0f: %s, %s\n", k, specs[k].axis_deg,
                       specs[k].presentation_deg, r.at("trigger").get<std::string>().c_str(),
                       r.at("held").get<bool>() ? "held" : "not held");
          return r.dump();
        });
    const std::vector<std::string>& lines = run.lines;
    const double wall = run.wall_seconds;
    const std::vector<json> recs = examples::parseRecords(lines);
    std::ostringstream cmd;
    cmd << "domo_give_and_take --reps " << reps << " --pause " << pause;
    writeReport(recs, cmd.str(), wall, out);
    return 0;
  });
}
