// domo_surface_place: SurfaceTest, AssistedGrasp, SurfacePlace (thesis §7.4, §8.2, §7.5; the order of
// PuttingStuffAway, §10.4, Fig. 10-16) on the simulated Domo, with the chapter 8 and the surface skill
// graphs on one Slate process. ShelfDetect finds the shelf's two green fiducials in the right eye,
// ShelfSeek fixates the point above the edge, SurfaceTest reaches along the camera ray and lowers the
// hand onto the shelf (recording its height); then AssistedGrasp finds the person (PersonDetect,
// PersonSeek), offers the open hand and grasps the bottle the person presses into the palm; SurfacePlace
// stands it on the shelf, its tip from the measured grasp and the prior "a bottle of length L"
// (domo/skills/grasp_tip_prior.hpp). Writes report.md and PNGs into --out; exits 0 on success.
//
// The robot's camera calibration is off by SimParams' realistic error (docs/sim.md, "Camera poses
// and calibration error") unless --perfect-calibration is given.
//
//   domo_surface_place --out DIR [--scenario FILE] [--size 160x120|320x240] [--perfect-calibration]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "domo/core/data_path.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/grasp_tip_prior.hpp"
#include "domo/skills/perception_runner.hpp"
#include "domo/skills/surface_skills.hpp"
#include "domo/slate/process.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

std::string fmt3(const Vec3& v) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.3f, %.3f, %.3f)", v.x(), v.y(), v.z());
  return b;
}

const char* triggerName(HandOverTrigger t) {
  switch (t) {
    case HandOverTrigger::contact: return "contact";
    case HandOverTrigger::offer_timeout: return "offer timeout";
    case HandOverTrigger::none: break;
  }
  return "none";
}

}  // namespace

int main(int argc, char** argv) {
  std::string out, scenario_file = dataPath("skills/scenarios/surface_place.json");
  examples::EyeSize size{160, 120};  // the tests' size; see docs/surface.md for 320×240
  CLI::App app{
      "SurfaceTest, AssistedGrasp, SurfacePlace (thesis §7.4, §8.2, §7.5) on the simulated Domo: the "
      "bottle a person hands over onto the shelf.",
      "domo_surface_place"};
  app.add_option("--out", out, "output folder (report.md and pictures)")->required();
  app.add_option("--scenario", scenario_file, "scenario file with a shelf, a person and a \"bottle\" the person holds")
      ->capture_default_str();
  examples::addEyeSize(app, size);
  bool perfect_calibration = false;
  app.add_flag("--perfect-calibration", perfect_calibration,
               "the robot knows its cameras exactly (default: the realistic calibration error of docs/sim.md)");
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  const int width = size.width, height = size.height;
  try {
    const examples::OutputDir dir(out);
    const sim::Scenario scenario = sim::loadScenario(scenario_file);
    const sim::ObjectSpec* spec = scenario.findObject("bottle");
    if (!scenario.shelf.enabled || !scenario.person.enabled || !spec || spec->held_by.empty()) {
      std::cerr << scenario_file << ": the scenario needs a shelf, a person and an object named \"bottle\" they hold\n";
      return 2;
    }
    sim::SimParams sp;
    sp.image_width = width;
    sp.image_height = height;
    sp.camera_rate_hz = 15.0;
    if (!perfect_calibration) sp.calibration = sim::CalibrationError::realistic();
    sim::SimRobot robot(scenario, sp);
    const kinematics::BodyKit kit(robot.robotModel());
    SteppedClock clock;
    clock.attach(robot);
    slate::Process process(clock);
    robot::RobotBridge bridge(process, robot);
    // Both skill graphs on the same body modules and right-arm primitives.
    const BodyModules body = BodyModules::declare(process, bridge, kit);
    const ArmPrimitives arm = ArmPrimitives::declare(process, body, body::Side::right);
    LatestValue<PersonPercept> person_percepts;
    LatestValue<ShelfPercept> shelf_percepts;
    CooperativeSkills c = CooperativeSkills::declare(process, body, arm, person_percepts);
    SurfaceSkills s = SurfaceSkills::declare(process, body, arm, shelf_percepts);
    auto& test = process.add<TaskRequest>("TestRequest", arm.task, *s.surface_test);
    auto& take = process.add<TaskRequest>("TakeRequest", arm.task, *c.assisted_grasp);
    auto& place = process.add<TaskRequest>("PlaceRequest", arm.task, *s.surface_place);
    // The prior knowledge: "the object handed over is a bottle of length L" (no TipEstimate yet).
    GraspTipPriorParams tp;
    tp.object_length = spec->length;
    const auto& tip = process.add<GraspTipPrior>(arm, *s.surface_place, tp);
    ShelfDetector shelf_detector;
    ShelfPerceptionRunner runner(robot, shelf_detector, shelf_percepts);
    PersonDetectorParams dp;
    dp.ses_origin_W = egoSphereOrigin(robot.robotModel());
    dp.seed = scenario.seed;
    PersonDetector person_detector(dp);
    PerceptionRunner person_runner(robot, person_detector, person_percepts);
    process.start();

    std::vector<std::string> events;
    auto event = [&](const std::string& e) {
      char b[64];
      const double bt = std::acos(std::clamp(robot.objectPose("bottle").linear()(2, 2), -1.0, 1.0)) * 180.0 / M_PI;
      std::snprintf(b, sizeof b, "%6.2f s  [bottle tilt %3.0f°]  ", process.now(), bt);
      events.push_back(b + e);
    };
    bool shelf_png = false;
    auto runUntil = [&](auto pred, double seconds) {
      for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
        process.runCycles(1);
        person_runner.poll();  // both runners read the right eye's newest frame
        if (runner.poll() && !shelf_png && runner.last().ok()) {
          // The right eye with ShelfDetect's stickers.
          cv::Mat img = runner.frame().image.clone();
          for (const Vec2& p : runner.last().pixel)
            cv::circle(img, cv::Point2d(p.x(), p.y()), 6, cv::Scalar(0, 0, 255), 1);
          cv::line(img, cv::Point2d(runner.last().pixel[0].x(), runner.last().pixel[0].y()),
                   cv::Point2d(runner.last().pixel[1].x(), runner.last().pixel[1].y()), cv::Scalar(0, 0, 255), 1);
          examples::writeImage(dir.file("right_eye_shelf.png"), img);
          shelf_png = true;
          event("ShelfDetect: both fiducials in the right eye");
        }
        if (pred()) return true;
      }
      return false;
    };
    auto finishedTest = [&] { return s.surface_test->successes() + s.surface_test->failures() > 0; };

    // 1. SurfaceTest (§7.4).
    test.set(true);
    event("SurfaceTest requested");
    runUntil([&] { return s.surface_test->stage() == slate::Stage::precondition; }, 15.0);
    event("SurfaceTest: shelf centred, CameraReach along the ray");
    runUntil([&] { return s.surface_test->stage() == slate::Stage::control; }, 20.0);
    event("SurfaceTest: CompliantLower");
    runUntil([&] { return s.surface_test->stage() != slate::Stage::control; }, 10.0);
    examples::writeImage(dir.file("external_surface_test.png"), robot.renderExternal());
    runUntil(finishedTest, 10.0);
    const SurfaceModel surface = s.surface_test->model();
    event(std::string("SurfaceTest finished: ") + toString(surface.outcome));
    test.set(false);
    const auto f = robot.fiducialPositions();
    const double truth_height = 0.5 * (f[0].z() + f[1].z()) - 0.0006;  // the stickers lie 0.6 mm above the board
    bool ok = surface.outcome == SurfaceOutcome::found;

    // 2. AssistedGrasp (§8.2, Fig. 8-8): the person hands the bottle over ("Domo, take").
    PlacementDecision decision;
    double tilt = M_PI, hand_distance = 0.0, handover_error = 0.0, grasp_tilt = M_PI;
    Vec3 bottle = Vec3::Zero(), truth_tip_H = Vec3::Zero();
    bool placed = false, taken = false;
    HandOverTrigger trigger = HandOverTrigger::none;
    if (ok) {
      runUntil([&] { return arm.retract.status().value().phase == MotorPhase::arrived; }, 6.0);
      sim::PersonAction hand_over;
      hand_over.type = sim::PersonAction::Type::hand_over;
      hand_over.object = "bottle";
      hand_over.hand = spec->held_by == "person_left" ? "left" : "right";
      hand_over.side = "right";
      hand_over.timeout = 30.0;
      robot.person().enqueue(hand_over);  // the orientation error drawn from N(0, 9°), §8.3.1
      take.set(true);
      event("AssistedGrasp requested; the person holds the bottle out");
      runUntil([&] { return c.assisted_grasp->stage() == slate::Stage::detect; }, 20.0);
      event("AssistedGrasp: the hand offered, waiting for contact");
      runUntil([&] { return c.assisted_grasp->successes() + c.assisted_grasp->failures() > 0; }, 25.0);
      taken = c.assisted_grasp->successes() > 0;
      trigger = c.assisted_grasp->lastTrigger();
      handover_error = robot.person().lastHandOverError();
      take.set(false);
      event(taken ? std::string("AssistedGrasp succeeded (grasp started by ") + triggerName(trigger) + ")"
                  : "AssistedGrasp failed");
      examples::writeImage(dir.file("external_grasp.png"), robot.renderExternal());
      runUntil([&] { return arm.retract.status().value().phase == MotorPhase::arrived; }, 6.0);
      // How the bottle sits in the hand (truth, for the report only).
      grasp_tilt = std::acos(std::clamp(
          std::abs((robot.handPose(body::Side::right).linear().col(1)).dot(robot.objectPose("bottle").linear().col(2))),
          0.0, 1.0));
      truth_tip_H = robot.handPose(body::Side::right).inverse() * robot.objectFeaturePoint("bottle");
      ok = taken && arm.grasp.output().value().grasped;
      event(ok ? "the bottle is held (GraspDetect), the arm at RetractArm's posture" : "the bottle is not held");
    }
    if (ok) {
      // 3. SurfacePlace (§7.5).
      place.set(true);
      event("SurfacePlace requested");
      runUntil([&] { return s.surface_place->stage() == slate::Stage::control; }, 20.0);
      event("SurfacePlace: above the shelf, lowering");
      runUntil([&] { return s.surface_place->stage() == slate::Stage::success; }, 8.0);
      event("SurfacePlace: contact, releasing");
      examples::writeImage(dir.file("external_contact.png"), robot.renderExternal());
      runUntil([&] { return s.surface_place->successes() + s.surface_place->failures() > 0; }, 8.0);
      placed = s.surface_place->successes() > 0;
      event(placed ? "SurfacePlace succeeded; RetractArm" : "SurfacePlace failed");
      place.set(false);
      decision = s.surface_place->decision();
      runUntil([] { return false; }, 2.5);
      const Iso3 B = robot.objectPose("bottle");
      bottle = B.translation();
      tilt = std::acos(std::clamp(B.linear().col(2).z(), -1.0, 1.0));
      hand_distance = (robot.handPose(body::Side::right).translation() - bottle).norm();
      examples::writeImage(dir.file("external_placed.png"), robot.renderExternal());
      examples::writeImage(dir.file("right_eye_placed.png"), robot.renderEye(robot::Eye::right).image);
    }
    const Vec3 e = scenario.shelf.position;
    const bool on_board = bottle.x() > e.x() && bottle.x() < e.x() + scenario.shelf.depth &&
                          std::abs(bottle.y() - e.y()) < 0.5 * scenario.shelf.width;
    const bool success = ok && taken && placed && tilt < 20.0 * M_PI / 180.0 && on_board &&
                         !robot.objectInHand("bottle", body::Side::right, 1);

    std::ofstream md = dir.open("report.md");
    md << "# SurfaceTest, AssistedGrasp and SurfacePlace on the simulated Domo\n\n"
       << "Scenario `" << scenario_file << "`, eyes " << width << "×" << height << ", " << process.now()
       << " s simulated, " << (perfect_calibration ? "perfect camera calibration" : "realistic calibration error")
       << ".\n\n"
       << "| | |\n|---|---|\n"
       << "| result | " << (success ? "**success**" : "**failure**") << " |\n"
       << "| SurfaceTest outcome | " << toString(surface.outcome) << " |\n"
       << "| shelf top (truth) | " << truth_height << " m |\n";
    if (surface.height.ok())
      md << "| shelf top (measured) | " << surface.height.value << " m (error "
         << 1000.0 * (surface.height.value - truth_height) << " mm) |\n";
    md << "| edge seen by ShelfDetect | " << fmt3(surface.edge_mid_W) << " m (truth " << fmt3(0.5 * (f[0] + f[1]))
       << ") |\n"
       << "| premature contact during CameraReach | " << (surface.premature_contact ? "yes (retracted)" : "no")
       << " |\n"
       << "| reach depth along the ray | " << surface.reach_depth << " m |\n"
       << "| hand above / at contact | " << fmt3(surface.hand_above_W) << " / " << fmt3(surface.hand_contact_W)
       << " |\n";
    if (decision.ok()) {
      md << "| g_a, ‖a‖, η = g_a/‖a‖ | " << 1000.0 * decision.aperture << " mm, " << 1000.0 * decision.axis_length
         << " mm, " << decision.stability << " → " << toString(decision.placement) << " |\n";
    }
    md << "| AssistedGrasp | " << (taken ? "took the bottle" : "did not take the bottle") << ", grasp started by "
       << triggerName(trigger) << ", " << c.assisted_grasp->totalCues() << " cue(s) |\n"
       << "| the person's hand-over orientation error (drawn) | " << handover_error * 180.0 / M_PI << "° |\n"
       << "| bottle axis to the grasp axis after RetractArm (truth) | " << grasp_tilt * 180.0 / M_PI << "° |\n"
       << "| tip x_t in {H} (GraspTipPrior) | " << fmt3(tip.tipH()) << " m |\n"
       << "| tip x_t in {H} (truth, after RetractArm) | " << fmt3(truth_tip_H) << " m |\n";
    md << "| bottle after placing | " << fmt3(bottle) << ", tilt " << tilt * 180.0 / M_PI << "°, "
       << (on_board ? "on the board" : "not on the board") << " |\n"
       << "| hand to bottle at the end | " << hand_distance << " m |\n\n## Events\n\n```\n";
    for (const auto& ev : events) md << ev << "\n";
    md << "```\n\n## What is simulated, what is prior knowledge\n\n"
       << "Sensed by the robot: the shelf's fiducials in the right eye (ShelfDetect), the shelf's height "
          "(SurfaceTest's hand stalling on it), the person's face (PersonDetect, PersonSeek), the hand-over "
          "(ContactDetect's contact, GraspDetect's grasp and its aperture g_a), the hand's pose (forward "
          "kinematics of the measured joints; the camera poses carry the calibration error).\n\n"
       << "Prior knowledge: the object handed over is a bottle of length " << spec->length
       << " m, held at its middle along the grasp axis with its top on the end of the axis that is higher when the "
          "grasp forms. SurfacePlace's tip x_t (TipEstimate's "
          "output, thesis ch. 9, not built yet) is that prior on the measured grasp: x_t = p_t + (g_a/2) x_H ± "
          "(L/2) y_H, the sign of the end of the grasp axis that pointed up when the grasp formed "
          "(domo/skills/grasp_tip_prior.hpp). The person's orientation error and any slip in the grasp are unknown "
          "to it.\n\n"
       << "Truth from the simulator appears only in this report (the rows marked truth, the bottle's tilt in "
          "the events and the result).\n\n";
    md << "Pictures: `right_eye_shelf.png` (ShelfDetect's stickers), `external_surface_test.png` (the hand on "
          "the shelf), "
       << "`external_grasp.png` (the bottle taken), `external_contact.png` (the bottle touching down), "
          "`external_placed.png`, `right_eye_placed.png`.\n";
    std::cout << (success ? "success" : "failure") << ": report in " << out << "/report.md\n";
    return success ? 0 : 1;
  } catch (const std::exception& ex) {
    std::cerr << "domo_surface_place: " << ex.what() << "\n";
    return 2;
  }
}
