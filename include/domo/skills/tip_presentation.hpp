#pragma once
// The presentation posture of TipUse's Precondition (thesis §9.5.4: "Given x_q, the TipPose module
// positions the manipulator at a depth such that the tip remains visible by the camera. We compute
// this depth as z_c = ‖x_q‖ f/u"): the arm posture that puts the grasped object, hand to predicted
// tip x_q, at depth z_c in front of the eye, both ends inside the field of view with the gaze on their
// midpoint, the object seen broadside rather than end-on, and the wrist far enough from its limits for
// WristWiggle's ±30° (ours: a search over wrist points around the eye's forward-down direction and
// wrist angles, with the swivel IK at the nearest canonical posture; docs/tip.md). Allocation-free.
#include "domo/kinematics/arm_kit.hpp"
#include "domo/skills/arm_modules.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::skills {

struct TipPresentationParams {
  double min_depth = 0.30;        // m: the object's midpoint at least this far from the eye (ours)
  double fov_margin = 0.6;        // the hand and the tip within this fraction of the half field of view (ours)
  double broadside = 0.8;         // the preferred sin of the angle between the object and the line of sight (ours)
  double wrist_clearance = 0.52;  // rad: the wrist angles this far inside their limits (ours: WristWiggle's ±30°)
  double azimuth_min = -0.6;      // rad: directions from the eye searched, about z of {W} (ours; right arm)
  double azimuth_max = 0.1;
  double elevation_min = -0.5;  // rad, below the horizon (ours: the gaze reaches it)
  double elevation_max = -0.1;
  int directions = 4;   // per angle
  int wrist_steps = 6;  // per wrist joint
  void validate() const;
};

struct TipPresentation {
  bool ok = false;
  ArmVec q = ArmVec::Zero();    // the arm posture
  Vec3 watch_H = Vec3::Zero();  // the midpoint of hand and x_q in {H}: where the gaze should go
  double depth = 0.0;           // m: the midpoint's distance from the eye
  double broadside = 0.0;       // sin of the angle between the object's axis and the line of sight
};

/// The presentation posture for predicted tip x_q (in {H}) seen from the eye at eye_W with intrinsics `camera`.
TipPresentation presentTip(const kinematics::ArmKit& kit, const Vec3& eye_W, const vision::CameraIntrinsics& camera,
                           const Vec3& x_q_H, const TipPresentationParams& p = {}) noexcept;

}  // namespace domo::skills
