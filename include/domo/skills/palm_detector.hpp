#pragma once
// PalmDetector: the perception part of PalmServo (thesis §9.6.1), run outside the Slate tick on every
// new image of one eye. "The palm is defined by the convex shape of the open hand projected into the
// image ... detected using the InterestRegions module of Section 6.2. However, we incorporate the hand
// motion prediction from Section 6.1.2 to increase the salience of moving hand edges ... Using the
// robot's kinematic model, we can also produce a rough prediction as to the scale and location of the
// palm feature in the image. This is used to filter unwanted detections on the hand such as the
// fingertips."
//
//   1. the visual motion model (vision::AffineMotionModel) on the previous and the new image, with the
//      hand-motion prediction A_hand of the palm point p_t (§6.1.2) from T_C_H of both images (the
//      frames' camera poses and the forward kinematics of the arm measured at their capture): edges
//      moving with the hand get the weight M_hand = max(0, k − M);
//   2. InterestRegions (§6.2, Eq. 6.4) on those weighted edges;
//   3. of the regions, those whose centre is near p_t's predicted pixel and whose radius is near the
//      palm's predicted image radius (f · palm_radius / z) — the kinematic filter; the strongest is the
//      palm, published as a TipSighting (a fresh detection of the previous image, with its T_C_H).
//
// Motion cues need motion: when p_t's predicted image motion between the two images is below
// min_hand_motion, A_hand cannot tell the hand from the background and nothing is detected.
// process() allocates (OpenCV buffers, the motion model's edge lists): never in a tick.
#include <array>
#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "domo/body/arm_model.hpp"
#include "domo/robot/camera_frame.hpp"
#include "domo/robot/robot.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/tip_percepts.hpp"
#include "domo/vision/affine_motion.hpp"
#include "domo/vision/interest_regions.hpp"

namespace domo::skills {

struct PalmDetectorParams {
  body::Side side = body::Side::right;
  robot::Eye eye = robot::Eye::right;
  Vec3 palm_point_H = Vec3(0.015, 0.0, 0.05);  // p_t (SurfacePlaceParams::palm_point_H)
  double palm_radius = 0.045;                  // m: the open hand's convex shape seen face on, as a circle (ours)
  double min_scale = 0.5;                      // a region's radius / the predicted radius must be within these (ours)
  double max_scale = 2.0;
  double max_offset = 1.0;       // × the predicted radius: how far the centre may be from p_t's pixel (ours)
  double min_hand_motion = 1.5;  // px between the images: below this no detection (ours)
  double min_response = 0.05;    // of the region (ours)
  vision::AffineMotionParams motion{};
  vision::InterestRegionParams regions{};

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// What one image gave.
struct PalmDetection {
  TipSighting sighting;           // status ok: the palm's pixel in the previous image, with its T_C_H
  Vec2 predicted = Vec2::Zero();  // p_t's pixel predicted from the kinematics (previous image)
  double predicted_radius = 0.0;  // px
  double predicted_motion = 0.0;  // px of p_t between the two images
  vision::InterestRegion region;  // the region taken (when ok)
  int regions = 0;                // regions found
  int candidates = 0;             // of which passed the kinematic filter
};

class PalmDetector {
 public:
  explicit PalmDetector(const body::RobotModel& model, const PalmDetectorParams& params = {});

  /// One new image with the arm's measured angles at its capture (arm order). The first image only
  /// primes the detector.
  const PalmDetection& process(const robot::CameraFrame& frame, const body::ArmModel::ArmVec& arm_angles);
  const PalmDetection& last() const noexcept { return result_; }
  const PalmDetectorParams& params() const noexcept { return params_; }
  const vision::MotionEstimate& motion() const noexcept { return motion_.last(); }

 private:
  PalmDetectorParams params_;
  body::ArmModel arm_;
  vision::AffineMotionModel motion_;
  vision::InterestRegions regions_;
  cv::Mat prev_;
  Iso3 prev_T_C_H_ = Iso3::Identity();
  double prev_stamp_ = 0.0;
  std::int64_t prev_index_ = -1;
  PalmDetection result_;
};

/// Runs a PalmDetector on the newest frames (outside the tick), with the arm angles measured nearest to
/// each frame's capture (a short history of robot states kept at each poll), and publishes sightings.
class PalmPerceptionRunner {
 public:
  PalmPerceptionRunner(robot::Robot& robot, PalmDetector& detector, LatestValue<TipSighting>& out);
  /// Records the state; processes a new frame if there is one. True if a frame was processed.
  bool poll();
  std::int64_t processed() const noexcept { return processed_; }
  std::int64_t published() const noexcept { return published_; }

 private:
  static constexpr std::size_t kHistory = 32;
  robot::Robot& robot_;
  PalmDetector& detector_;
  LatestValue<TipSighting>& out_;
  robot::CameraFrame frame_;
  robot::RobotState state_;
  std::array<double, kHistory> stamps_{};
  std::array<body::ArmModel::ArmVec, kHistory> angles_{};
  std::size_t count_ = 0;
  std::int64_t last_index_ = -1;
  std::int64_t processed_ = 0;
  std::int64_t published_ = 0;
};

}  // namespace domo::skills
