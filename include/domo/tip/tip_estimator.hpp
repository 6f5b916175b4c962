#pragma once
// Maximum-likelihood estimate of the tool tip in the hand frame, thesis §9.1.3, Eq. 9.5:
//   x̂_t = argmax_x  log p(x) + Σ_i log p(d_i | x, c_i),
// with p(d | x, c) the mixture of Eq. 9.1 (tip_likelihood.hpp) and p(x) the support prior
// (position_prior.hpp); the objective itself is TipObjective (tip_objective.hpp).
//
// The search protocol (docs/tip.md):
//   1. reject non-finite input (invalid_input) and data with fewer than two distinct views — the
//      camera focal point, seen from {H}, must move by at least min_baseline (indeterminate);
//   2. start points: the task prior x_q when one is given (§9.5.2), plus candidates triangulated from
//      sampled pairs of detection rays (§9.4.1), ranked on a sample of the detections by a
//      truncated-quadratic (MSAC) approximation of Eq. 9.5;
//   3. refine x_q and the best `refinements` triangulated start points on all detections and keep
//      the most probable;
//   4. significance: report no_estimate when the data do not show a tip at all — too few detections
//      are more likely tip than false at x̂_t (absolutely or as a fraction), the log-likelihood ratio of
//      x̂_t against the model in which every detection is false (Eq. 9.1 with only its false term) is
//      below a threshold growing with the number of detections, or the inlier views spread over too
//      little hand rotation (ours; docs/tip.md);
//   5. report indeterminate when the tip is not determined by the data (§9.1.4: e.g. rotations only
//      in the image plane leave the depth free): the Cramér-Rao standard deviation of x̂_t along its
//      worst direction, from the Fisher information of the probable detections, exceeds max_stddev.
// The local refinement of step 3 is chosen in the params (TipRefiner): Ceres (ceres::TinySolver,
// Levenberg-Marquardt whose model is the analytic Hessian of the negative log-posterior, i.e. damped
// Newton steps, accepted on its exact value) or NLopt's LN_NELDERMEAD, the thesis's own method. The
// header exposes neither Ceres nor NLopt.
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/tip/position_prior.hpp"
#include "domo/tip/tip_likelihood.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::tip {

/// The local optimiser that refines each start point (step 3 of the protocol).
enum class TipRefiner {
  ceres_lm,     // ceres::TinySolver Levenberg-Marquardt on the analytic Newton model (ours; the default)
  nelder_mead,  // NLopt LN_NELDERMEAD, as the thesis did with SciPy (§9.1.3)
};

/// Why an estimate is not ok (TipEstimate::rejection); `none` when it is.
enum class TipRejection {
  none,                // status ok
  invalid_input,       // a non-finite detection, pose or start point (invalid_input)
  too_few_detections,  // fewer than two detections (no_estimate)
  single_view,         // the focal point, seen from {H}, moved less than min_baseline (indeterminate)
  no_start_point,      // no ray pair and no x_q to start from (no_estimate)
  too_few_inliers,     // fewer than min_inliers, or than min_inlier_fraction of the detections (no_estimate)
  not_significant,     // log-likelihood ratio against all-false below the threshold (no_estimate)
  narrow_rotation,     // the inlier views span less than min_inlier_rotation of hand rotation (no_estimate)
  undetermined,        // Cramér-Rao std dev along the worst direction above max_stddev (indeterminate)
};

inline std::string_view toString(TipRejection r) noexcept {
  switch (r) {
    case TipRejection::none: return "none";
    case TipRejection::invalid_input: return "invalid_input";
    case TipRejection::too_few_detections: return "too_few_detections";
    case TipRejection::single_view: return "single_view";
    case TipRejection::no_start_point: return "no_start_point";
    case TipRejection::too_few_inliers: return "too_few_inliers";
    case TipRejection::not_significant: return "not_significant";
    case TipRejection::narrow_rotation: return "narrow_rotation";
    case TipRejection::undetermined: return "undetermined";
  }
  return "unknown";
}

inline std::string_view toString(TipRefiner r) noexcept {
  switch (r) {
    case TipRefiner::ceres_lm: return "ceres_lm";
    case TipRefiner::nelder_mead: return "nelder_mead";
  }
  return "unknown";
}

struct TipEstimatorParams {
  TipLikelihoodParams likelihood;  // Eq. 9.1 (σ_t = 5 px, σ_f = 150 px, m = 0.5)
  PositionPriorParams prior;       // Eq. 9.5 prior p(x_t): ≤ 0.5 m from the hand, outside the body

  // Start points (ours; documented in docs/tip.md).
  int seed_pairs = 16;                  // candidate tips triangulated from pairs of detection rays
  int seed_attempts = 256;              // pairs drawn at most to find seed_pairs valid candidates
  double seed_min_rotation = 0.2618;    // rad, min hand rotation between the two views of a pair (15°, as §9.4.2)
  double seed_max_ray_distance = 0.02;  // m, max distance between the two rays of a pair
  int seed_score_detections = 40;       // detections (evenly spaced) used to rank the candidates
  int refinements = 1;                  // best distinct triangulated candidates refined on all
                                        // detections (x_q, when given, is refined in addition)
  double refinement_separation = 0.01;  // m, candidates closer than this count as one
  std::uint64_t seed = 0x7a11;          // seeds the pair sampling (same data → same estimate)

  // Refinement.
  TipRefiner refiner = TipRefiner::ceres_lm;  // the local optimiser of each start point
  int max_iterations = 100;                   // ceres_lm: Levenberg-Marquardt iterations per start
  double max_step = 0.02;                     // m, ceres_lm: longest undamped Newton step tried
  int max_evaluations = 2000;                 // nelder_mead: objective evaluations per start
  double nelder_mead_step = 0.01;             // m, nelder_mead: initial simplex size
  double nelder_mead_xtol = 1e-4;             // m, nelder_mead: stop when a step moves x less than this (SciPy's xtol)
  double nelder_mead_ftol = 1e-4;  // nats, nelder_mead: ... or changes Eq. 9.5 by less than this (SciPy's ftol)

  // Significance (ours; docs/tip.md): do the data show a tip at all? Calibrated on uniformly random
  // detections paired with the poses of real wiggles (no tool) against synthetic wiggles of the tools.
  int min_inliers = 6;                               // detections more likely tip than false at x̂_t
  double min_inlier_fraction = 0.05;                 // ... and at least this fraction of the detections
  double min_log_likelihood_ratio = 30.0;            // nats, log-likelihood ratio of x̂_t against all-false ...
  double log_likelihood_ratio_per_detection = 0.25;  // nats, ... plus this much per detection
  double min_inlier_rotation = 0.0873;  // rad, RMS hand rotation of the inlier views about their mean (5°)

  // Determinacy (§9.1.4).
  double min_baseline = 0.01;  // m, the focal point in {H} must move at least this much
  double max_stddev = 0.02;    // m, Cramér-Rao std dev of x̂_t along its worst direction

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// The estimate x̂_t and what it rests on. Meaningful only when the Stamped status is ok; once a
/// refinement has run (rejection no_start_point or later) the diagnostics — covariance, inliers, the
/// log-likelihood ratio, the inlier rotation — are filled in whatever the status, and `rejection`
/// says which check failed.
struct TipEstimate {
  Vec3 x_H = Vec3::Zero();                      // x̂_t: the tip in {H}, m
  Mat3 covariance = Mat3::Zero();               // m², inverse Fisher information of the probable detections
  double worst_stddev = 0.0;                    // m, sqrt of the largest eigenvalue of covariance
  double log_posterior = 0.0;                   // Eq. 9.5 objective at x̂_t (nats, log px⁻² per detection)
  int detections = 0;                           // detections used
  int inliers = 0;                              // detections with tip probability > 0.5 at x̂_t
  int starts = 0;                               // start points refined
  int evaluations = 0;                          // Eq. 9.5 evaluations on all detections (refinement; for
                                                // ceres_lm each accepted one is followed by a derivative pass)
  int ranking_evaluations = 0;                  // start points scored (rankingCost on the sample)
  int iterations = 0;                           // optimiser iterations summed over the starts
  bool from_prior = false;                      // the winning start was the task prior x_q
  double log_likelihood_ratio = 0.0;            // nats, Eq. 9.5 at x̂_t minus log Π_i m N(0, σ_f² I)(d_i)
  double inlier_rotation = 0.0;                 // rad, RMS hand rotation of the inlier views about their mean
  TipRejection rejection = TipRejection::none;  // why the status is not ok
};

class TipEstimator {
 public:
  /// Throws std::invalid_argument for bad parameters (TipEstimatorParams::validate) or camera.
  explicit TipEstimator(const vision::CameraIntrinsics& camera = {}, const TipEstimatorParams& p = {});
  ~TipEstimator();
  TipEstimator(TipEstimator&&) noexcept;
  TipEstimator& operator=(TipEstimator&&) noexcept;

  const TipEstimatorParams& params() const noexcept;

  /// x̂_t from detections d_i with configurations c_i (Eq. 9.5), started from the task prior x_q
  /// when given (§9.5.2). Status: ok; no_estimate (fewer than two detections, no start point, or the
  /// data show no tip: too few probable detections, too small a likelihood ratio against all-false,
  /// too little rotation among the probable views); indeterminate (fewer than two distinct views, or
  /// x̂_t not determined by the data, §9.1.4); invalid_input (a non-finite detection, pose or x_q).
  /// TipEstimate::rejection names the check that failed.
  Stamped<TipEstimate> estimate(const std::vector<TipObservation>& observations,
                                const std::optional<Vec3>& x_q = std::nullopt, double stamp = 0.0);

  /// Only the local refinement of Eq. 9.5 from x0 (no start-point search), with the same checks and
  /// status as estimate(): for a warm start, e.g. the previous x̂_t after a few new detections.
  Stamped<TipEstimate> refineFrom(const std::vector<TipObservation>& observations, const Vec3& x0, double stamp = 0.0);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace domo::tip
