// VisualSearch (thesis Appendix A 36, §7.4) on the simulated Domo: ShelfSeek's search mode scans the
// gaze at random until ShelfDetect, on the rendered right-eye frames, sees the shelf's fiducials; then
// VisualFixate centres it. The head starts turned away so that the shelf is out of view. Without a
// shelf it keeps scanning in different directions and never reports centred. The eyes' calibration is
// off by CalibrationError::realistic().
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "domo/core/clock.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/body_modules.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/shelf_detect.hpp"
#include "domo/skills/surface_test.hpp"
#include "domo/slate/process.hpp"
#include "domo/vision/pinhole_camera.hpp"
#include "surface_test_util.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

// Where the head looks before the search starts: up and to the left, the shelf (in front of the right
// arm, below the eyes) out of view.
const Vec3 kAway(0.6, 1.0, 1.1);

struct SearchRig {
  sim::SimRobot robot;
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  LatestValue<ShelfPercept> percepts;
  ShelfDetector detector;
  ShelfPerceptionRunner runner;
  ShelfDetect* detect = nullptr;
  ShelfSeek* seek = nullptr;

  explicit SearchRig(const sim::Scenario& scenario)
      : robot(scenario, test::shelfSimParams(160, 120)), runner(robot, detector, percepts) {
    test::lookAt(robot, kAway, 2.0);  // fixture: the starting gaze, before the process runs
    clock = SteppedClock(robot.timeNs());
    clock.attach(robot);
    process = std::make_unique<slate::Process>(clock);
    bridge = std::make_unique<robot::RobotBridge>(*process, robot);
    detect = &process->add<ShelfDetect>(percepts);
    ShelfSeekParams sp;
    sp.origin_W = egoSphereOrigin(robot.robotModel());
    sp.head.image_width = 160.0;
    sp.head.focal_length = robot.eyeIntrinsics().f;
    seek = &process->add<ShelfSeek>(*bridge, detect->output(), robot.robotModel(), sp);
    process->start();
  }

  // Truth, for scoring: how many of the shelf's fiducials project into the right eye's image.
  int fiducialsInView() const {
    const vision::PinholeCamera eye(robot.trueEyeIntrinsics(robot::Eye::right));
    int n = 0;
    for (const Vec3& f : robot.fiducialPositions()) {
      const auto px = eye.project(robot.cameraPose(robot::Eye::right), f);
      n += px && eye.inImage(*px) ? 1 : 0;
    }
    return n;
  }
  // Truth: the right eye's optical axis in {W}.
  Vec3 gazeDirection() const { return robot.cameraPose(robot::Eye::right).linear().col(2); }

  void cycle() {
    process->runCycles(1);
    runner.poll();
  }
};

}  // namespace

TEST(VisualSearchSim, FindsAndCentresAShelfThatStartsOutOfView) {
  SearchRig rig(test::shelfScenario());
  ASSERT_EQ(rig.fiducialsInView(), 0) << "the search must start with the shelf out of view";
  // Time bound: 40 s (20 search points at one per 2 s). Measured: the shelf first seen at 5.9 s (the 3rd
  // search point) and lost again while fixating (a sticker left the view with the eye tilt at its
  // limit, the neck and head pitch still catching up); seen again at 16.8 s and centred at 24.3 s.
  double found = -1.0, centred = -1.0;
  int search_targets = 0;
  Vec3 last_target = Vec3::Zero();
  for (int i = 0; i < 4000 && centred < 0.0; ++i) {
    rig.cycle();
    const ShelfSeekStatus& s = rig.seek->status().value();
    if (s.mode == ShelfSeekMode::search && (s.target_W - last_target).norm() > 1e-9) {
      ++search_targets;
      last_target = s.target_W;
    }
    if (found < 0.0 && s.mode == ShelfSeekMode::fixate) found = rig.process->now();
    if (s.mode == ShelfSeekMode::fixate && s.centred && rig.process->now() - s.centred_since >= 0.3) {
      centred = rig.process->now();
    }
  }
  ASSERT_GT(found, 0.0) << "ShelfDetect never saw the shelf in " << search_targets << " search points";
  ASSERT_GT(centred, 0.0) << "found at " << found << " s but never centred";
  EXPECT_GE(search_targets, 1);
  EXPECT_EQ(rig.fiducialsInView(), 2);  // truth: both stickers in the rendered view once centred
  // The shelf the seek fixates is the real one: its edge (ShelfDetect, through the calibrated model)
  // within the calibration error of the truth.
  const ShelfState& shelf = rig.detect->output().value();
  ASSERT_TRUE(shelf.present());
  const auto f = rig.robot.fiducialPositions();
  EXPECT_LT((shelf.edge_mid.value - 0.5 * (f[0] + f[1])).norm(), 0.08);
  RecordProperty("found_ms", static_cast<int>(std::lround(1000 * found)));
  RecordProperty("centred_ms", static_cast<int>(std::lround(1000 * centred)));
  RecordProperty("search_points", search_targets);
}

TEST(VisualSearchSim, WithoutAShelfItKeepsScanningAndNeverCentres) {
  sim::Scenario none = test::shelfScenario();
  none.shelf.enabled = false;
  SearchRig rig(none);
  std::vector<Vec3> gaze;    // the true gaze direction at the end of each search point
  std::vector<double> miss;  // rad between it and the direction to that search point
  Vec3 last_target = Vec3::Zero();
  int search_targets = 0;
  bool ever_centred = false, ever_fixate = false, ever_present = false;
  for (int i = 0; i < 2000; ++i) {  // 20 s: ten search points
    rig.cycle();
    const ShelfSeekStatus& s = rig.seek->status().value();
    ever_centred = ever_centred || s.centred;
    ever_fixate = ever_fixate || s.mode != ShelfSeekMode::search;
    ever_present = ever_present || rig.detect->output().value().present();
    if ((s.target_W - last_target).norm() > 1e-9) {
      if (search_targets > 0) {
        gaze.push_back(rig.gazeDirection());  // settled on the previous point
        // How far the settled gaze is from the search point it was sent to (recorded, not checked).
        const Vec3 to = (last_target - rig.robot.cameraPose(robot::Eye::right).translation()).normalized();
        miss.push_back(std::acos(std::clamp(to.dot(gaze.back()), -1.0, 1.0)));
      }
      ++search_targets;
      last_target = s.target_W;
    }
  }
  EXPECT_FALSE(ever_present);
  EXPECT_FALSE(ever_fixate);
  EXPECT_FALSE(ever_centred);
  EXPECT_GE(search_targets, 10);  // one per 2 s
  // Different directions: the gazes span at least 30° in azimuth and 10° in elevation. They do not
  // settle on the search points themselves: from this start the eye pans pin at their limit and the
  // neck pan runs on, so the settled gaze is 26-108° from the point it was sent to (median_miss_deg;
  // docs/surface.md) — a known limitation of the gaze control, not checked here.
  ASSERT_GE(gaze.size(), 8u);
  double az_min = 1e9, az_max = -1e9, el_min = 1e9, el_max = -1e9;
  for (const Vec3& d : gaze) {
    az_min = std::min(az_min, std::atan2(d.y(), d.x()));
    az_max = std::max(az_max, std::atan2(d.y(), d.x()));
    el_min = std::min(el_min, std::asin(std::clamp(d.z(), -1.0, 1.0)));
    el_max = std::max(el_max, std::asin(std::clamp(d.z(), -1.0, 1.0)));
  }
  EXPECT_GT(az_max - az_min, 30.0 * M_PI / 180.0);
  EXPECT_GT(el_max - el_min, 10.0 * M_PI / 180.0);
  RecordProperty("azimuth_span_deg", static_cast<int>(std::lround((az_max - az_min) * 180 / M_PI)));
  std::sort(miss.begin(), miss.end());
  RecordProperty("median_miss_deg", static_cast<int>(std::lround(miss[miss.size() / 2] * 180 / M_PI)));
  RecordProperty("elevation_span_deg", static_cast<int>(std::lround((el_max - el_min) * 180 / M_PI)));
}
