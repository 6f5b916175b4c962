#pragma once
// TipTracker: TipServo's visual feature tracker (thesis §9.2.2 steps 3-4), outside the Slate tick.
//
//   "Whenever p(d_i | x̂_t, c_i) > ε ... (re)initialize a visual feature tracker at d_i. Use the 2D tracked
//   feature to create an online approximation of the 3D tip location y_t."
//
// TipServo gates each fresh detection in its tick and writes its decision on TipServo::feedback(); this
// front end reads it, starts a block tracker (attention::BlockTracker, §8.1.2's 4×4 block matching) at
// the detection's pixel in the detection's own frame (kept in a short history of grey frames; the
// nearest one kept if that frame is gone), tracks the block forward through the frames since, and then
// in every new eye frame. Each tracked pixel goes to TipServo as a TipSighting{tracked = true} with
// T_C_H from the body model at the joint angles that frame was captured at (HandEye), never the
// simulator's.
//
// The fresh detections come from a TipPerception collecting continuously (its optional `sightings`
// output, docs/tip.md "TipServo on rendered frames"); the tracker forwards them to TipServo's one
// LatestValue<TipSighting>, so both sources reach the module through the one hand-off. A LatestValue
// keeps only the newest value, so poll() writes at most one sighting per call: a fresh detection first
// (the gate must see it), a tracked pixel held back to the next call — the process ticks TipServo
// between polls, several times per 30 Hz frame.
//
// Allocates (image conversion, the history): not for a Slate tick.
#include <cstdint>
#include <memory>

#include "domo/attention/block_tracker.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/robot/camera_frame.hpp"
#include "domo/robot/robot.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/tip_modules.hpp"
#include "domo/skills/tip_percepts.hpp"

namespace domo::skills {

struct TipTrackerParams {
  robot::Eye eye = robot::Eye::right;
  attention::BlockTrackerParams block{};  // 4×4 block, ±3 px per frame (§8.1.2)
  // Frames kept to start a track on the detection's own frame: TipServo answers within a tick or two
  // (10 ms each) of the detection, 8 frames are 0.27 s at 30 Hz (ours).
  int history = 8;
  // A track must move with the hand (ours): the block's displacement since it started is compared with
  // the displacement of x̂_t's projection over the same frames (TipServo's x̂_t through the frames' T_C_H);
  // once they differ by more than drift_px + drift_fraction × the predicted displacement, the block is
  // on something else (the background behind the tip) and the track is dropped.
  double drift_px = 8.0;
  double drift_fraction = 0.25;

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// What the tracker did so far (for tests and reports).
struct TipTrackerStats {
  std::int64_t frames = 0;          // eye frames processed
  std::int64_t detections = 0;      // fresh detections forwarded to TipServo
  std::int64_t reinitialised = 0;   // tracks (re)started on TipServo's feedback
  std::int64_t start_failures = 0;  // feedback whose block did not fit the image
  std::int64_t frame_not_kept = 0;  // of the starts, those on a frame other than the detection's
  std::int64_t tracked = 0;         // tracked sightings written
  std::int64_t lost = 0;            // tracks lost (confidence low for too long)
  std::int64_t drifted = 0;         // tracks dropped for not moving with the hand
  bool tracking = false;            // a track is running
  Vec2 pixel = Vec2::Zero();        // its last pixel
  std::int64_t pixel_frame = -1;    // and that pixel's frame
};

class TipTracker {
 public:
  /// `feedback`: TipServo::feedback(); `detections`: TipPerception's sightings output (may be nullptr:
  /// then only tracked pixels are written); `out`: the LatestValue TipServo reads. The model, the robot
  /// and the LatestValues must outlive this object.
  TipTracker(robot::Robot& robot, const body::RobotModel& model, body::Side side,
             LatestValue<TipServoFeedback>& feedback, LatestValue<TipSighting>* detections,
             LatestValue<TipSighting>& out, const TipTrackerParams& params = {});
  ~TipTracker();
  TipTracker(const TipTracker&) = delete;
  TipTracker& operator=(const TipTracker&) = delete;

  /// Takes TipServo's feedback, a new eye frame if there is one, and a new fresh detection; writes at
  /// most one sighting. Returns true if a sighting was written.
  bool poll();

  const TipTrackerStats& stats() const noexcept;
  const TipTrackerParams& params() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace domo::skills
