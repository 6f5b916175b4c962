#pragma once
// The detection model of the tool tip, thesis §9.1.3, Eq. 9.1:
//   p(d | x_t, c) = (1 − m) N(T_c(x_t), σ_t² I)(d) + m N(0, σ_f² I)(d),
// a circular Gaussian about the projection T_c(x_t) of the tip through the kinematic chain and the
// pinhole camera, mixed with a broad Gaussian about the image centre for false detections.
// Everything is evaluated in log space (log-sum-exp), so a detection thousands of pixels from the
// prediction still has a finite, exact log-likelihood.
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "domo/core/types.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::tip {

/// Parameters of Eq. 9.1 (values of thesis §9.1.4).
struct TipLikelihoodParams {
  double sigma_t = 5.0;    // px, std dev of a true tip detection about the projected tip T_c(x_t)
  double sigma_f = 150.0;  // px, std dev of a false detection about the image centre
  double m = 0.5;          // mixing weight of false detections, in [0, 1)

  /// Throws std::invalid_argument naming the bad field.
  void validate() const {
    if (!(sigma_t > 0.0) || !std::isfinite(sigma_t))
      throw std::invalid_argument("TipLikelihoodParams: sigma_t must be > 0");
    if (!(sigma_f > 0.0) || !std::isfinite(sigma_f))
      throw std::invalid_argument("TipLikelihoodParams: sigma_f must be > 0");
    if (!(m >= 0.0 && m < 1.0)) throw std::invalid_argument("TipLikelihoodParams: m must be in [0, 1)");
  }
};

/// One detection d_i of the tip and the configuration c_i in which it was seen. The configuration
/// enters only through T_C_H, the hand frame {H} in the camera frame {C} given by the kinematic
/// model (the camera → hand chain at the joint angles of c_i).
struct TipObservation {
  Vec2 pixel = Vec2::Zero();      // d_i: pixel k' counted from the upper-left corner
  Iso3 T_C_H = Iso3::Identity();  // c_i: pose of {H} in {C} when d_i was seen

  bool finite() const noexcept { return pixel.allFinite() && T_C_H.matrix().allFinite(); }
};

/// log(e^a + e^b) without overflow or underflow; −∞ operands are allowed.
inline double logSumExp(double a, double b) noexcept {
  if (a < b) std::swap(a, b);
  if (a == -std::numeric_limits<double>::infinity()) return a;
  return a + std::log1p(std::exp(b - a));
}

/// Log-density of the 2D circular Gaussian N(μ, σ² I) at a point whose squared distance from μ is q.
inline double logGaussian2(double q, double sigma) noexcept {
  return -q / (2.0 * sigma * sigma) - std::log(2.0 * M_PI * sigma * sigma);
}

/// Eq. 9.1 for a given camera. Stateless apart from its parameters; cheap to copy.
class TipLikelihood {
 public:
  explicit TipLikelihood(const vision::CameraIntrinsics& camera = {}, const TipLikelihoodParams& p = {})
      : camera_(camera), p_(p) {
    p_.validate();
    log_tip_weight_ = std::log1p(-p_.m);
    log_false_weight_ = p_.m > 0.0 ? std::log(p_.m) : -std::numeric_limits<double>::infinity();
  }

  const TipLikelihoodParams& params() const noexcept { return p_; }
  const vision::PinholeCamera& camera() const noexcept { return camera_; }

  /// T_c(x): the pixel at which the tip x_H (in {H}) appears in configuration T_C_H; nullopt when
  /// the point is not in front of the camera.
  std::optional<Vec2> predict(const Vec3& x_H, const Iso3& T_C_H) const noexcept {
    return camera_.project(T_C_H * x_H);
  }

  /// log[(1 − m) N(T_c(x), σ_t² I)(d)] — the tip term; −∞ when x is behind the camera.
  double logTipTerm(const Vec2& pixel, const Vec3& x_H, const Iso3& T_C_H) const noexcept {
    const auto k = predict(x_H, T_C_H);
    if (!k) return -std::numeric_limits<double>::infinity();
    return log_tip_weight_ + logGaussian2((pixel - *k).squaredNorm(), p_.sigma_t);
  }

  /// log[m N(0, σ_f² I)(d)] — the false-detection term, d measured from the principal point.
  double logFalseTerm(const Vec2& pixel) const noexcept {
    const Vec2 centred = pixel - Vec2(camera_.intrinsics().uc, camera_.intrinsics().vc);
    return log_false_weight_ + logGaussian2(centred.squaredNorm(), p_.sigma_f);
  }

  /// log p(d | x, c), Eq. 9.1 (units: log px⁻²). −∞ only if m = 0 and x is behind the camera.
  double logLikelihood(const Vec2& pixel, const Vec3& x_H, const Iso3& T_C_H) const noexcept {
    // Eq. 9.1 (§9.1.3)
    return logSumExp(logTipTerm(pixel, x_H, T_C_H), logFalseTerm(pixel));
  }
  double logLikelihood(const TipObservation& o, const Vec3& x_H) const noexcept {
    return logLikelihood(o.pixel, x_H, o.T_C_H);
  }

  /// p(d | x, c), Eq. 9.1, in px⁻².
  double likelihood(const Vec2& pixel, const Vec3& x_H, const Iso3& T_C_H) const noexcept {
    return std::exp(logLikelihood(pixel, x_H, T_C_H));
  }
  double likelihood(const TipObservation& o, const Vec3& x_H) const noexcept {
    return likelihood(o.pixel, x_H, o.T_C_H);
  }

  /// Posterior probability that d is a detection of the tip rather than a false detection.
  double tipProbability(const Vec2& pixel, const Vec3& x_H, const Iso3& T_C_H) const noexcept {
    const double a = logTipTerm(pixel, x_H, T_C_H);
    if (a == -std::numeric_limits<double>::infinity()) return 0.0;
    return std::exp(a - logSumExp(a, logFalseTerm(pixel)));
  }

 private:
  vision::PinholeCamera camera_;
  TipLikelihoodParams p_;
  double log_tip_weight_ = 0.0;
  double log_false_weight_ = 0.0;
};

}  // namespace domo::tip
