#pragma once
// The Sensory EgoSphere (thesis §6.3, §6.3.1, Fig. 6-5): a short-term spatial memory in the robot's
// own spherical frame {S}, where features sensed at different times, rates and in different frames
// are brought together, and from which one gaze target x_S is chosen.
//
// Frame {S} is {W} translated to the midpoint between the eyes with the head looking straight ahead
// (t_SW_org). libdomo's {W} has x forward, y left, z up (data/domo.urdf), so with [x, y, z] = x_W −
// t_SW_org and r = |[x, y, z]|:
//     θ = atan2(y, x)   yaw in the transverse plane, + to the robot's left
//     φ = asin(z / r)   pitch in the sagittal plane, + up
// and [0, 0] points straight ahead. (The thesis writes θ = arctan(x/z), φ = arcsin(y/r) in axes with
// z forward; atan2 keeps points behind the robot out of the front hemisphere instead of folding
// them onto it.) A pixel of unknown depth is placed where its ray meets the sphere of radius 500 mm
// about the origin of {S}, so r = 0.5 m exactly and the point stays on the pixel's ray.
//
// Features (§6.3.1) are registered by name once; their detections are low-pass filtered (a
// first-order filter with time constant filter_time_constant) and each has a monostable timeout:
// a feature not refreshed for feature_timeout (1 s) is forgotten. These are plain stamped times;
// the Slate module that owns an SES triggers them from its detectors and reads gazeTarget().
// Updates and reads never allocate.
#include <optional>
#include <string>
#include <vector>

#include "domo/attention/gaze_arbiter.hpp"
#include "domo/attention/ses_point.hpp"
#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::attention {

struct EgoSphereParams {
  Vec3 origin_W = Vec3::Zero();       // t_SW_org: eye midpoint in {W} with the head straight ahead, m
  double unknown_depth_radius = 0.5;  // radius of the sphere pixels of unknown depth lie on, m (§6.3)
  double feature_timeout = 1.0;       // monostable timeout of a feature, s (§6.3.1)
  double filter_time_constant = 0.1;  // low-pass filter of feature locations, s (not in the thesis)
  int max_features = 32;              // features that can be registered
  GazeArbiterParams gaze{};           // arbitration of the gaze target among writers

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// The transforms between {W}, {S} and the camera (§6.3).
class EgoSphereFrame {
 public:
  explicit EgoSphereFrame(const Vec3& origin_W = Vec3::Zero()) : origin_W_(origin_W) {}

  const Vec3& origin() const noexcept { return origin_W_; }

  /// x_S = [θ, φ, r] of a world point (§6.3). r = 0 at the origin, where θ = φ = 0.
  SesPoint fromWorld(const Vec3& x_W) const noexcept;
  /// The world point of x_S.
  Vec3 toWorld(const SesPoint& x_S) const noexcept;
  /// The SES point of a pixel of unknown depth: its ray from the camera at T_W_C meets the sphere of
  /// the given radius about {S}'s origin. nullopt if the ray misses the sphere (the camera is
  /// outside it and looks away) or the input is not finite.
  std::optional<SesPoint> fromPixel(const Vec2& pixel, const vision::PinholeCamera& camera, const Iso3& T_W_C,
                                    double radius) const noexcept;
  /// The pixel at which the camera at T_W_C sees x_S; nullopt if behind the camera.
  std::optional<Vec2> toPixel(const SesPoint& x_S, const vision::PinholeCamera& camera,
                              const Iso3& T_W_C) const noexcept;

 private:
  Vec3 origin_W_;
};

using FeatureId = int;

class SensoryEgoSphere {
 public:
  explicit SensoryEgoSphere(const EgoSphereParams& params = {});

  const EgoSphereParams& params() const noexcept { return params_; }
  const EgoSphereFrame& frame() const noexcept { return frame_; }

  /// Registers a feature ("face", "waving hand", "right hand", "tip", "fiducial", …) at set-up.
  /// Throws std::invalid_argument if the name is empty or taken, or max_features are registered.
  FeatureId addFeature(const std::string& name);
  std::optional<FeatureId> findFeature(const std::string& name) const;
  const std::string& featureName(FeatureId id) const;
  int featureCount() const noexcept { return int(features_.size()); }

  /// A detection of a feature at x_S seen at time `stamp` (s). Low-pass filtered into the feature's
  /// location and refreshes its timeout; a feature that had timed out restarts at x_S. Returns false
  /// (and changes nothing) for an unknown id, a non-finite point or stamp, or r < 0.
  bool update(FeatureId id, const SesPoint& x_S, double stamp) noexcept;
  /// A detection at a world point.
  bool updateWorld(FeatureId id, const Vec3& x_W, double stamp) noexcept;
  /// A detection at a pixel of unknown depth (placed on the 500 mm sphere), seen by a camera at T_W_C.
  bool updatePixel(FeatureId id, const Vec2& pixel, const vision::PinholeCamera& camera, const Iso3& T_W_C,
                   double stamp) noexcept;

  /// The filtered location of a feature at time `now`: ok while younger than the timeout; stale once
  /// it has timed out (it has been removed from the SES); no_estimate if never seen or unknown.
  Stamped<SesPoint> feature(FeatureId id, double now) const noexcept;
  bool active(FeatureId id, double now) const noexcept { return feature(id, now).ok(); }

  /// The gaze-target arbitration (§6.3.1): writers register with a fixed priority, write their
  /// targets each cycle, and arbitrate() picks x_S.
  GazeArbiter& gaze() noexcept { return gaze_; }
  const GazeArbiter& gaze() const noexcept { return gaze_; }
  /// A writer asks to look at a feature: writes its current location if the feature is active at
  /// `now`; returns false (and writes nothing) otherwise.
  bool requestGazeAt(GazeWriterId writer, FeatureId id, double now, double priority_increment = 0.0) noexcept;

 private:
  struct Feature {
    std::string name;
    Vec3 filtered = Vec3::Zero();  // low-passed location in {S} Cartesian coordinates, m
    double last = 0.0;             // stamp of the last detection
    bool seen = false;
  };
  EgoSphereParams params_;
  EgoSphereFrame frame_;
  std::vector<Feature> features_;
  GazeArbiter gaze_;
};

}  // namespace domo::attention
