#pragma once
// Fig. 9-9's set-up on the simulated Domo (thesis §9.2.3), shared by the TipServo test on rendered frames
// and domo_tip_servo_experiment: a tool in the right hand (ToolWiggleRig's fixture), x̂_t from TipEstimate
// on a rendered wiggle, then TipPose and TipServo each tracing the projection of their tip around a
// square of the 320 × 240 right-eye image at a fixed depth from the camera (pixelDepthTarget, the
// camera pose from the forward kinematics of the measured head joints).
//
// TipServo's perception is the real one, on the rendered frames: a TipPerception collecting
// continuously gives the fresh detections (its `sightings` output), TipTracker forwards them to TipServo
// and tracks the block TipServo's gate re-initialises it on. As in the thesis, after x̂_t has been
// servoed to the start point the wrist is wiggled for 5 s to initialise y_t (WristWiggle with x̂_t as its
// x_q, ±30° and at most 2 px per frame of predicted tip motion), then the square is traced with y_t
// updated online.
//
// The true tip (the simulator's feature point through the true camera) only scores the run: every new
// frame of a trace is a TraceSample.
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/hand_eye.hpp"
#include "domo/skills/pixel_target.hpp"
#include "domo/skills/tip_modules.hpp"
#include "domo/skills/tip_tracker.hpp"
#include "support/tool_wiggle.hpp"

namespace domo::examples {

struct TipServoTraceSetup {
  ToolWiggleSetup wiggle;  // the tool, its grasp, the calibration error, TipEstimate's wiggle
  // Fixture: the tool welded to the palm where the grasp put it (§9.2.3: "the robot rigidly grasped a long
  // spoon"; the simulated fingers alone let it turn in the hand when the wrist is wiggled).
  bool rigid_grasp = true;
  double depth = 0.35;             // m from the camera along its optical axis (§9.2.3)
  double side_px = 100.0;          // the square's side (§9.2.3), centred on the principal point
  double step_px = 5.0;            // the target moves along the square in steps of this many pixels (ours)
  double step_time = 0.2;          // s per step: one lap of 400 px in 16 s (ours)
  double approach_time = 5.0;      // s at the start corner before a lap (ours: the arm settles)
  double servo_wiggle_time = 5.0;  // s of wrist motion that initialises y_t before TipServo's lap (§9.2.3)
  double estimate_timeout = 20.0;  // s: the longest first wiggle (TipEstimate's x̂_t)
  // Fresh detections also while the arm moves along the square (true: §9.2.3, "during this time, the
  // spoon's motion was used to update y_t"), or only while the wrist is wiggled (false: the tracker
  // alone updates y_t during the lap; measured worse, docs/tip.md).
  bool lap_detections = true;
  skills::TipPoseModuleParams pose{};  // TipPose.right
  skills::TipServoParams servo{};      // TipServo.right
  skills::TipTrackerParams tracker{};
  bool verbose = false;  // print the controller's state every 0.25 s (stderr)
};

/// One eye frame during a lap.
struct TraceSample {
  double t = 0.0;                     // robot time, s
  Vec2 desired = Vec2::Zero();        // the target pixel then
  Vec2 true_px = Vec2::Zero();        // the true tip's pixel (true camera; scoring)
  Vec2 controlled_px = Vec2::Zero();  // the controlled tip (x̂_t or y_t) through the robot's own model
  double square_error = 0.0;          // px: the true tip's distance from the square
  double desired_error = 0.0;         // px: the true tip's distance from the target pixel
  bool online = false;                // the controller used y_t in this cycle
};

struct TraceResult {
  std::vector<TraceSample> samples;
  skills::TipControlStatus status;    // the module's status at the end
  double start_square_error = 0.0;    // px, the true tip at the start corner before the lap
  skills::TipTrackerStats tracker{};  // TipServo only
  std::int64_t fresh_detections = 0;  // TipServo only: the continuous TipPerception's detections
  // TipServo only, the gate against the truth (scoring): of the fresh detections of the whole servo run
  // (approach, wiggle, lap), those within `near_px` of the true tip's pixel in their frame, those the
  // gate p(d | x̂_t, c) > ε admits (recomputed with TipServo's OnlineTip: x̂_t does not change), and both.
  double near_px = 10.0;
  int gate_detections = 0, gate_near_tip = 0, gate_admitted = 0, gate_admitted_near_tip = 0;
  bool in_hand = true;  // the tool was still in the hand at the end (simulator; scoring)
};

class TipServoRig {
 public:
  explicit TipServoRig(const TipServoTraceSetup& setup);
  ~TipServoRig();

  /// The first wiggle: until TipEstimate publishes x̂_t (or the timeout). True if x̂_t has status ok.
  bool estimate();
  /// TipPose: x̂_t to the start corner, then one lap.
  TraceResult tracePose();
  /// TipServo: x̂_t to the start corner, the wrist wiggled to initialise y_t, back to the start, one lap.
  TraceResult traceServo();

  /// The square's corners (the start first, then clockwise in the image) and the lap's waypoints.
  const std::vector<Vec2>& corners() const noexcept { return corners_; }
  const std::vector<Vec2>& waypoints() const noexcept { return waypoints_; }
  /// The true tip's pixel (true camera and pose; scoring only), (1e9, 1e9) behind the camera.
  Vec2 trueTipPixel() const;
  /// The distance from a pixel to the square's outline.
  double squareError(const Vec2& px) const;
  /// The right eye's pose from the forward kinematics of the measured joints.
  Iso3 eyePose();

  ToolWiggleRig& rig() noexcept { return *rig_; }
  skills::TipPoseModule& pose() noexcept { return *pose_; }
  skills::TipServo& servo() noexcept { return *servo_; }
  const skills::TipPerception& stream() const noexcept { return *stream_; }
  const TipServoTraceSetup& setup() const noexcept { return setup_; }

 private:
  class TargetWriter;
  class PriorFeed;
  void build(ToolWiggleRig& rig, const skills::BodyModules& body);
  /// One 10 ms cycle; with `servo_perception` the continuous detections and the tracker are polled.
  void step(bool servo_perception);
  void run(double seconds, bool servo_perception);
  TraceResult lap(skills::TipControlModule& module, skills::TaskRequest& request, TargetWriter& target, bool servo);
  skills::TipTarget targetAt(const Vec2& px);

  TipServoTraceSetup setup_;
  // Declared before the rig: its modules hold references to them.
  skills::LatestValue<skills::TipSighting> servo_sightings_;  // what TipServo reads
  skills::LatestValue<skills::TipSighting> fresh_;            // the continuous TipPerception's detections
  skills::LatestValue<skills::TipRequest> stream_requests_;
  skills::LatestValue<skills::ObjectTip> stream_results_;
  std::unique_ptr<ToolWiggleRig> rig_;
  std::unique_ptr<skills::HandEye> eyes_;
  skills::TipPoseModule* pose_ = nullptr;
  skills::TipServo* servo_ = nullptr;
  skills::TaskRequest* pose_request_ = nullptr;
  skills::TaskRequest* servo_request_ = nullptr;
  TargetWriter* pose_target_ = nullptr;
  TargetWriter* servo_target_ = nullptr;
  PriorFeed* prior_feed_ = nullptr;
  std::unique_ptr<skills::TipPerception> stream_;
  std::unique_ptr<skills::TipTracker> tracker_;
  std::vector<Vec2> corners_, waypoints_;
  std::map<std::int64_t, Vec2> true_px_;        // the true tip's pixel per frame of the servo run (scoring)
  skills::TipControlModule* active_ = nullptr;  // the module of the lap under way (verbose output)
  std::int64_t cycles_ = 0;
};

}  // namespace domo::examples
