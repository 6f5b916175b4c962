#pragma once
// The online tip update of TipServo, thesis §9.2.2 (Fig. 9-8, right):
//   2-3. a detection d_i whose likelihood p(d_i | x̂_t, c_i) (Eq. 9.1) exceeds ε (re)initialises the
//        visual feature tracker at d_i;
//   4.   y_t is the point closest to x̂_t on the ray in {H} through the tracked feature — the most
//        likely point on that ray under a 3D Gaussian error about x̂_t;
//   5.   TipPose uses y_t in place of x̂_t (tipForControl).
// Runs in the 100 Hz sensorimotor loop: no allocation, no exceptions after construction; invalid
// input is reported through the status.
#include <cmath>

#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/tip/ray_geometry.hpp"
#include "domo/tip/tip_likelihood.hpp"

namespace domo::tip {

struct OnlineTipParams {
  TipLikelihoodParams likelihood;  // Eq. 9.1
  double epsilon = 4.0e-5;         // px⁻², ε: re-initialise the tracker when p(d | x̂_t, c) > ε; the
                                   // default ≈ Eq. 9.1 at 3 σ_t from the prediction (ours)
  double max_age = 1.0;            // s, y_t older than this is stale and control falls back to x̂_t (ours)
};

class OnlineTip {
 public:
  /// x_hat: the batch estimate x̂_t in {H} (TipEstimator). Throws std::invalid_argument on bad
  /// parameters or a non-finite x_hat.
  OnlineTip(const vision::CameraIntrinsics& camera, const Vec3& x_hat, const OnlineTipParams& p = {})
      : likelihood_(camera, p.likelihood), x_hat_(x_hat), p_(p) {
    if (!x_hat.allFinite()) throw std::invalid_argument("OnlineTip: x_hat is not finite");
    if (!(p.epsilon >= 0.0) || !std::isfinite(p.epsilon))
      throw std::invalid_argument("OnlineTip: epsilon must be >= 0");
    if (!(p.max_age > 0.0)) throw std::invalid_argument("OnlineTip: max_age must be > 0");
  }

  const Vec3& xHat() const noexcept { return x_hat_; }
  const OnlineTipParams& params() const noexcept { return p_; }

  /// Replaces x̂_t (a new batch estimate); the online estimate is cleared.
  void resetEstimate(const Vec3& x_hat) noexcept {
    if (!x_hat.allFinite()) return;
    x_hat_ = x_hat;
    y_ = Stamped<Vec3>{0.0, Status::no_estimate, Vec3::Zero()};
  }

  /// Step 2-3: true if the detection is probably the tip, p(d | x̂_t, c) > ε, so the tracker should
  /// be (re)initialised at it. False for non-finite input.
  bool shouldReinitialiseTracker(const Vec2& detection, const Iso3& T_C_H) const noexcept {
    if (!detection.allFinite() || !T_C_H.matrix().allFinite()) return false;
    return likelihood_.likelihood(detection, x_hat_, T_C_H) > p_.epsilon;
  }

  /// Step 4: y_t from the tracked feature's pixel in configuration T_C_H, stamped `stamp`. Returns
  /// invalid_input (and keeps the previous y_t) for non-finite input.
  Stamped<Vec3> updateTracked(const Vec2& tracked_pixel, const Iso3& T_C_H, double stamp) noexcept {
    if (!tracked_pixel.allFinite() || !T_C_H.matrix().allFinite() || !std::isfinite(stamp)) {
      return Stamped<Vec3>{stamp, Status::invalid_input, Vec3::Zero()};
    }
    const Ray r = handRay(likelihood_.camera(), tracked_pixel, T_C_H);
    y_ = Stamped<Vec3>{stamp, Status::ok, closestPointOnRay(r, x_hat_)};
    return y_;
  }

  /// The latest y_t, stale when older than max_age at time `now`, no_estimate before the first update.
  Stamped<Vec3> onlineEstimate(double now) const noexcept {
    if (!y_.ok()) return y_;
    if (now - y_.stamp > p_.max_age) return Stamped<Vec3>{y_.stamp, Status::stale, y_.value};
    return y_;
  }

  /// Step 5: the tip TipPose should control — y_t while fresh, otherwise x̂_t.
  Vec3 tipForControl(double now) const noexcept {
    const auto y = onlineEstimate(now);
    return y.ok() ? y.value : x_hat_;
  }

 private:
  TipLikelihood likelihood_;
  Vec3 x_hat_;
  OnlineTipParams p_;
  Stamped<Vec3> y_{0.0, Status::no_estimate, Vec3::Zero()};
};

}  // namespace domo::tip
