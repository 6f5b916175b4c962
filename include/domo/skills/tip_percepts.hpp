#pragma once
// The fixed-size values the chapter 9 tool-use modules exchange (docs/tip.md): the tip of the
// grasped object as TipEstimate estimates it, and the sightings of it in the eye images that the
// perception front end (outside the Slate tick) hands to TipServo.
#include <cstdint>

#include "domo/core/status.hpp"
#include "domo/core/types.hpp"

namespace domo::skills {

/// The grasped object's tip in {H} (TipEstimate's output, §9.1): x̂_t and what it rests on.
struct ObjectTip {
  Stamped<Vec3> tip_H;             // x̂_t in {H}, m (ok: estimated; indeterminate / no_estimate: not)
  Mat3 covariance = Mat3::Zero();  // m², of x̂_t (0 when unknown, e.g. a prior or a fixture's tip)
  double radius = 0.0;             // m, the generalised tip's size (§9.3; 0: a point tip)
  int detections = 0;              // detections the estimate used
  int inliers = 0;                 // of which probably the tip
  std::uint32_t sequence = 0;      // counts the estimates published (a new x̂_t has a new sequence)
};

/// The tip seen in one eye image (§9.2.2): a fresh detection (the fastest-moving point while the
/// wrist rotates) or the visual feature tracker's pixel, with the configuration it was seen in.
struct TipSighting {
  double stamp = 0.0;                   // capture time of the image, s (robot clock)
  std::int64_t frame = -1;              // camera frame index
  Status status = Status::no_estimate;  // ok: pixel is a sighting
  Vec2 pixel = Vec2::Zero();            // px in the eye image
  Iso3 T_C_H = Iso3::Identity();        // {H} in {C} at capture (forward kinematics of the measured joints)
  bool tracked = false;                 // from the tracker (true) or a fresh detection (false)
};

}  // namespace domo::skills
