#pragma once
// The objective of the tip estimate, thesis §9.1.3: the log-posterior of Eq. 9.5,
//   log p(x) + Σ_i log p(d_i | x, c_i),
// with p(d | x, c) the mixture of Eq. 9.1 (tip_likelihood.hpp) and p(x) the support prior
// (position_prior.hpp), evaluated fast over a fixed set of detections; its square-root
// least-squares form, analytic derivatives and Fisher information. The search for its maximum
// (start points, local refinement, determinacy) is TipEstimator's (tip_estimator.hpp).
#include <memory>
#include <vector>

#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/tip/position_prior.hpp"
#include "domo/tip/tip_likelihood.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::tip {

/// Eq. 9.5 over a fixed set of detections (copied once into a flat layout). Used by TipEstimator;
/// exposed for tests and benchmarks. Not thread-safe: cost() keeps per-detection scratch that
/// derivatives() reuses.
class TipObjective {
 public:
  /// Throws std::invalid_argument for bad camera, likelihood or prior parameters.
  TipObjective(const vision::CameraIntrinsics& camera, const TipLikelihoodParams& likelihood,
               const PositionPriorParams& prior);
  ~TipObjective();
  TipObjective(TipObjective&&) noexcept;
  TipObjective& operator=(TipObjective&&) noexcept;

  /// Replaces the detections. invalid_input (and no detections loaded) if a pixel or a pose is not
  /// finite; ok otherwise.
  [[nodiscard]] Status setObservations(const std::vector<TipObservation>& observations);
  int size() const noexcept;

  /// log p(x) + Σ_i log p(d_i | x, c_i) (Eq. 9.5).
  double logPosterior(const Vec3& x_H) const noexcept;
  /// Eq. 9.5 over `count` evenly spaced detections only.
  double logPosteriorSample(const Vec3& x_H, int count) const noexcept;
  /// The score that ranks start points: over `count` evenly spaced detections, the sum of the
  /// truncated quadratic min(u_i, h_far,i) (u_i = ‖T_c(x) − d_i‖²/2σ_t², h_far,i the cost of a
  /// false detection) — the MSAC approximation of −Eq. 9.5 without its exp and log. Lower is better.
  double rankingCost(const Vec3& x_H, int count) const noexcept;
  /// Σ_i log max_d p(d | x, c_i): logPosterior(x) = this − cost(x).
  double logLikelihoodBound() const noexcept;
  /// Σ_i log[m N(0, σ_f² I)(d_i)]: the log-likelihood of the detections if all of them are false
  /// (Eq. 9.1 with only its false term); −∞ when m = 0.
  double allFalseLogLikelihood() const noexcept;
  /// The posterior tip probability w_i of every detection at x into w (size() values).
  void tipProbabilities(const Vec3& x_H, double* w) const noexcept;

  /// The square-root form used by Levenberg-Marquardt: residuals r (2 per detection, then one per
  /// prior constraint) with ½‖r‖² = −logPosterior(x) + Σ_i log max_d p(d | x, c_i), and optionally
  /// their Jacobian dr/dx (column-major, residualCount() × 3).
  int residualCount() const noexcept;
  void residuals(const Vec3& x_H, double* r, double* jacobian) const noexcept;

  /// Cost c = −logPosterior(x) + Σ_i log max_d p(d | x, c_i) (≥ 0 up to the prior), its analytic
  /// gradient and Hessian (the second derivatives of Eq. 9.1 through the pinhole projection; the
  /// prior's Gauss-Newton term). The Hessian can be indefinite away from the optimum.
  struct Derivatives {
    double cost = 0.0;
    Vec3 gradient = Vec3::Zero();
    Mat3 hessian = Mat3::Zero();
    Mat3 fisher = Mat3::Zero();   // Σ_i w_i E_iᵀE_i / σ_t² (see fisherInformation)
    Mat3 scoring = Mat3::Zero();  // fisher + the prior's Gauss-Newton term: a positive
                                  // semi-definite model of the Hessian (Fisher scoring)
    int inliers = 0;              // detections with tip probability w_i > 0.5
  };
  Derivatives derivatives(const Vec3& x_H) const noexcept;
  /// The cost alone; a following derivatives() call at the same x reuses this evaluation.
  double cost(const Vec3& x_H) const noexcept;

  /// Fisher information Σ_i w_i E_iᵀE_i / σ_t² with w_i the tip probability of d_i and E_i = ∂T_c(x)/∂x.
  Mat3 fisherInformation(const Vec3& x_H, int* inliers) const noexcept;

 private:
  struct Data;
  std::unique_ptr<Data> d_;
};

}  // namespace domo::tip
