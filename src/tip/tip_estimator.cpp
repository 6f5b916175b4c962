// The tip estimate of thesis §9.1.3-9.1.4 (Eq. 9.5): the search protocol around TipObjective —
// checks, start points, local refinement (tip_refiner.hpp), determinacy. See docs/tip.md.
#include "domo/tip/tip_estimator.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "domo/core/random.hpp"
#include "domo/tip/ray_geometry.hpp"
#include "domo/tip/tip_objective.hpp"
#include "tip_refiner.hpp"

namespace domo::tip {

void TipEstimatorParams::validate() const {
  likelihood.validate();
  prior.validate();
  auto fail = [](const std::string& what) { throw std::invalid_argument("TipEstimatorParams: " + what); };
  if (seed_pairs < 0) fail("seed_pairs must be >= 0");
  if (seed_attempts < 0) fail("seed_attempts must be >= 0");
  if (!(seed_min_rotation >= 0.0)) fail("seed_min_rotation must be >= 0");
  if (!(seed_max_ray_distance > 0.0)) fail("seed_max_ray_distance must be > 0");
  if (seed_score_detections < 1) fail("seed_score_detections must be >= 1");
  if (refinements < 1) fail("refinements must be >= 1");
  if (!(refinement_separation >= 0.0)) fail("refinement_separation must be >= 0");
  if (refiner != TipRefiner::ceres_lm && refiner != TipRefiner::nelder_mead) {
    fail("refiner must be ceres_lm or nelder_mead");
  }
  if (max_iterations < 1) fail("max_iterations must be >= 1");
  if (!(max_step > 0.0)) fail("max_step must be > 0");
  if (max_evaluations < 1) fail("max_evaluations must be >= 1");
  if (!(nelder_mead_step > 0.0)) fail("nelder_mead_step must be > 0");
  if (!(nelder_mead_xtol > 0.0)) fail("nelder_mead_xtol must be > 0");
  if (!(nelder_mead_ftol >= 0.0)) fail("nelder_mead_ftol must be >= 0");
  if (!(min_baseline >= 0.0)) fail("min_baseline must be >= 0");
  if (!(max_stddev > 0.0)) fail("max_stddev must be > 0");
  if (min_inliers < 0) fail("min_inliers must be >= 0");
  if (!(min_inlier_fraction >= 0.0 && min_inlier_fraction <= 1.0)) fail("min_inlier_fraction must be in [0, 1]");
  if (!std::isfinite(min_log_likelihood_ratio)) fail("min_log_likelihood_ratio must be finite");
  if (!(log_likelihood_ratio_per_detection >= 0.0 && std::isfinite(log_likelihood_ratio_per_detection))) {
    fail("log_likelihood_ratio_per_detection must be finite and >= 0");
  }
  if (!(min_inlier_rotation >= 0.0 && min_inlier_rotation <= M_PI)) fail("min_inlier_rotation must be in [0, pi]");
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Candidate {
  Vec3 x;
  double score;  // −rankingCost on the sample (higher is better)
  bool prior;
};

}  // namespace

struct TipEstimator::Impl {
  Impl(const vision::CameraIntrinsics& camera, const TipEstimatorParams& p)
      : camera_(camera),
        p_((p.validate(), p)),
        objective_(camera, p.likelihood, p.prior),
        refiner_(makeLocalRefiner(p)) {}

  Stamped<TipEstimate> estimate(const std::vector<TipObservation>& obs, const std::optional<Vec3>& x_q, double stamp) {
    TipEstimate est;
    if (x_q && !x_q->allFinite()) return reject(stamp, Status::invalid_input, TipRejection::invalid_input, est);
    const Status prepared = prepare(obs, est);
    if (prepared != Status::ok) return {stamp, prepared, est};
    const int ns = p_.seed_score_detections;

    // Start points: x_q (§9.5.2), then ray pairs (§9.4.1) ranked by the MSAC score on a sample.
    candidates_.clear();
    if (x_q) candidates_.push_back({*x_q, -objective_.rankingCost(*x_q, ns), true});
    est.ranking_evaluations = (x_q ? 1 : 0) + addRayPairCandidates(obs, ns);
    if (candidates_.empty()) return reject(stamp, Status::no_estimate, TipRejection::no_start_point, est);
    // The prior start is always refined; the rest by rank, skipping near-duplicates.
    std::stable_sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
      if (a.prior != b.prior) return a.prior;
      return a.score > b.score;
    });
    starts_.clear();
    for (const Candidate& c : candidates_) {
      if (static_cast<int>(starts_.size()) >= p_.refinements + (x_q ? 1 : 0)) break;
      bool distinct = true;
      for (const Candidate& s : starts_) distinct = distinct && (s.x - c.x).norm() >= p_.refinement_separation;
      if (distinct) starts_.push_back(c);
    }
    // Eq. 9.5 (§9.1.3)
    // x̂_t = argmax over the refined start points of log p(x) + Σ_i log p(d_i | x, c_i).
    double best = -kInf;
    TipObjective::Derivatives at_best;
    for (const Candidate& s : starts_) {
      const TipObjective::Derivatives d = refineAndMeasure(s.x, est);
      const double lp = objective_.logLikelihoodBound() - d.cost;
      if (lp > best) {
        best = lp;
        at_best = d;
        est.x_H = refined_;
        est.from_prior = s.prior;
      }
    }
    return {stamp, finish(obs, est, best, at_best), est};
  }

  Stamped<TipEstimate> refineFrom(const std::vector<TipObservation>& obs, const Vec3& x0, double stamp) {
    TipEstimate est;
    if (!x0.allFinite()) return reject(stamp, Status::invalid_input, TipRejection::invalid_input, est);
    const Status prepared = prepare(obs, est);
    if (prepared != Status::ok) return {stamp, prepared, est};
    const TipObjective::Derivatives d = refineAndMeasure(x0, est);
    est.x_H = refined_;
    return {stamp, finish(obs, est, objective_.logLikelihoodBound() - d.cost, d), est};
  }

  vision::PinholeCamera camera_;
  TipEstimatorParams p_;

 private:
  static Stamped<TipEstimate> reject(double stamp, Status status, TipRejection why, TipEstimate& est) {
    est.rejection = why;
    return {stamp, status, est};
  }

  // Validates the input, loads the objective and checks for two distinct views (§9.1.4); sets
  // est.rejection when it returns anything but ok.
  Status prepare(const std::vector<TipObservation>& obs, TipEstimate& est) {
    const int n = static_cast<int>(obs.size());
    est.detections = n;
    const Status loaded = objective_.setObservations(obs);  // rejects a non-finite detection or pose
    if (loaded != Status::ok) {
      est.rejection = TipRejection::invalid_input;
      return loaded;
    }
    if (n < 2) {
      est.rejection = TipRejection::too_few_detections;
      return Status::no_estimate;
    }
    // The focal point, seen from {H}, must move between views.
    origins_.resize(n);
    double baseline = 0.0;
    for (int i = 0; i < n; ++i) {
      origins_[i] = -(obs[i].T_C_H.linear().transpose() * obs[i].T_C_H.translation());
      baseline = std::max(baseline, (origins_[i] - origins_[0]).norm());
    }
    if (baseline < p_.min_baseline) {
      est.rejection = TipRejection::single_view;
      return Status::indeterminate;
    }
    return Status::ok;
  }

  // Candidates triangulated from sampled pairs of detection rays (§9.4.1), scored on `ns` detections
  // and appended to candidates_. Returns how many were scored.
  int addRayPairCandidates(const std::vector<TipObservation>& obs, int ns) {
    const int n = static_cast<int>(obs.size());
    const auto& k = camera_.intrinsics();
    // The ray in {H} through detection i; its direction is not normalised, which
    // closestPointsBetweenRays does not need.
    auto rayOf = [&](int i) {
      const Vec2& px = obs[i].pixel;
      const Vec3 in_camera((px.x() - k.uc) / k.f, (px.y() - k.vc) / k.f, 1.0);
      return Ray{origins_[i], obs[i].T_C_H.linear().transpose() * in_camera};
    };
    Rng rng(p_.seed);
    int scored = 0;
    for (int pass = 0; pass < 2 && scored == 0; ++pass) {
      // The second pass, only when the first found nothing, accepts any pair of distinct views.
      const double cos_min = std::cos(pass == 0 ? p_.seed_min_rotation : 0.0);
      const double max_dist = pass == 0 ? p_.seed_max_ray_distance : 5.0 * p_.seed_max_ray_distance;
      for (int a = 0; a < p_.seed_attempts && scored < p_.seed_pairs; ++a) {
        const std::uint64_t bits = rng.engine()();  // both indices from one draw
        const int i = static_cast<int>((bits >> 32) % static_cast<std::uint64_t>(n));
        const int j = static_cast<int>((bits & 0xffffffffu) % static_cast<std::uint64_t>(n));
        if (i == j) continue;
        const Mat3& Ri = obs[i].T_C_H.linear();
        const Mat3& Rj = obs[j].T_C_H.linear();
        if (0.5 * (Ri.cwiseProduct(Rj).sum() - 1.0) > cos_min) continue;  // cos of the relative rotation
        const auto c = closestPointsBetweenRays(rayOf(i), rayOf(j));
        if (!c || c->distance > max_dist || supportViolation(p_.prior, c->midpoint) > 0.0) continue;
        candidates_.push_back({c->midpoint, -objective_.rankingCost(c->midpoint, ns), false});
        ++scored;
      }
    }
    return scored;
  }

  // Refines from x0 into refined_ and returns the derivatives there.
  TipObjective::Derivatives refineAndMeasure(const Vec3& x0, TipEstimate& est) {
    refined_ = x0;
    TipObjective::Derivatives d;
    LocalRefiner::Result r = refiner_->refine(objective_, refined_, d);
    if (!r.has_derivatives) {
      d = objective_.derivatives(refined_);
      ++r.evaluations;
    }
    est.evaluations += r.evaluations;
    est.iterations += r.iterations;
    ++est.starts;
    return d;
  }

  // The spread of the hand rotations over the inlier views (w_i > 0.5 at x): the RMS angle between
  // each inlier view's rotation R_i (of T_C_H) and their chordal mean — Σ R_i projected onto SO(3) by
  // its SVD. An RMS rather than the largest pairwise rotation, so that one chance inlier far from the
  // others (a false detection that happens to fall near T_c(x̂_t)) does not make a narrow set look wide.
  double inlierRotation(const std::vector<TipObservation>& obs, const Vec3& x) {
    const int n = static_cast<int>(obs.size());
    weights_.resize(n);
    objective_.tipProbabilities(x, weights_.data());
    Mat3 sum = Mat3::Zero();
    int k = 0;
    for (int i = 0; i < n; ++i) {
      if (!(weights_[i] > 0.5)) continue;
      sum += obs[i].T_C_H.linear();
      ++k;
    }
    if (k < 2) return 0.0;
    const Eigen::JacobiSVD<Mat3> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 flip = Mat3::Identity();
    flip(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    const Mat3 mean = svd.matrixU() * flip * svd.matrixV().transpose();
    double sum_sq = 0.0;
    for (int i = 0; i < n; ++i) {
      if (!(weights_[i] > 0.5)) continue;
      // The rotation between R_i and the mean: acos((tr(meanᵀ R_i) − 1) / 2).
      const double c = 0.5 * (mean.cwiseProduct(obs[i].T_C_H.linear()).sum() - 1.0);
      const double angle = std::acos(std::clamp(c, -1.0, 1.0));
      sum_sq += angle * angle;
    }
    return std::sqrt(sum_sq / k);
  }

  // Significance (ours) and determinacy from the Cramér-Rao bound of the probable detections (§9.1.4).
  // Every diagnostic is computed before any check decides, so a rejected estimate still reports them.
  Status finish(const std::vector<TipObservation>& obs, TipEstimate& est, double log_posterior,
                const TipObjective::Derivatives& d) {
    est.log_posterior = log_posterior;
    est.inliers = d.inliers;
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(d.fisher);
    const double lmin = eig.eigenvalues()[0];
    est.worst_stddev = lmin > 0.0 ? 1.0 / std::sqrt(lmin) : kInf;
    if (lmin > 0.0) {
      est.covariance =
          eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
    }
    // Eq. 9.1 (§9.1.3)
    // Against the model in which every detection is false, p(d_i) = m N(0, σ_f² I)(d_i): the
    // log-likelihood ratio Eq. 9.5(x̂_t) − Σ_i log m N(0, σ_f² I)(d_i) (the prior term log p(x̂_t) ≤ 0).
    est.log_likelihood_ratio = log_posterior - objective_.allFalseLogLikelihood();
    est.inlier_rotation = inlierRotation(obs, est.x_H);
    const double n = static_cast<double>(est.detections);
    Status status = Status::ok;
    auto fail = [&](Status s, TipRejection why) {
      if (status != Status::ok) return;
      status = s;
      est.rejection = why;
    };
    if (est.inliers < std::max(2, p_.min_inliers) || est.inliers < p_.min_inlier_fraction * n) {
      fail(Status::no_estimate, TipRejection::too_few_inliers);
    }
    if (!(est.log_likelihood_ratio >= p_.min_log_likelihood_ratio + p_.log_likelihood_ratio_per_detection * n)) {
      fail(Status::no_estimate, TipRejection::not_significant);
    }
    if (est.inlier_rotation < p_.min_inlier_rotation) fail(Status::no_estimate, TipRejection::narrow_rotation);
    if (!(est.worst_stddev <= p_.max_stddev)) fail(Status::indeterminate, TipRejection::undetermined);
    return status;
  }

  TipObjective objective_;
  std::unique_ptr<LocalRefiner> refiner_;
  Vec3 refined_ = Vec3::Zero();
  std::vector<Vec3> origins_;
  std::vector<double> weights_;  // tip probabilities at x̂_t (significance)
  std::vector<Candidate> candidates_, starts_;
};

TipEstimator::TipEstimator(const vision::CameraIntrinsics& camera, const TipEstimatorParams& p)
    : impl_(std::make_unique<Impl>(camera, p)) {}
TipEstimator::~TipEstimator() = default;
TipEstimator::TipEstimator(TipEstimator&&) noexcept = default;
TipEstimator& TipEstimator::operator=(TipEstimator&&) noexcept = default;
const TipEstimatorParams& TipEstimator::params() const noexcept { return impl_->p_; }
Stamped<TipEstimate> TipEstimator::estimate(const std::vector<TipObservation>& obs, const std::optional<Vec3>& x_q,
                                            double stamp) {
  return impl_->estimate(obs, x_q, stamp);
}
Stamped<TipEstimate> TipEstimator::refineFrom(const std::vector<TipObservation>& obs, const Vec3& x0, double stamp) {
  return impl_->refineFrom(obs, x0, stamp);
}

}  // namespace domo::tip
