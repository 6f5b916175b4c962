// The tip objective of thesis §9.1.3 (each equation cited where it is implemented): its value, its
// square-root least-squares form, its derivatives and Fisher information. See docs/tip.md.
#include "domo/tip/tip_objective.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>

namespace domo::tip {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinDepth = 1e-6;    // m, points nearer the focal plane project nowhere
constexpr double kCapCost = 1e6;      // nats, cost of an impossible detection (m = 0, behind camera)
constexpr double kSmallU = 1e-4;      // below this u the residual scale uses its Taylor series
constexpr double kMinWeight = 1e-12;  // tip probability below which a detection adds no derivative terms
constexpr double kBehind = -1.0;      // the u of a detection whose camera has x behind it (u >= 0 otherwise)

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// One detection d_i and its configuration c_i, flattened for the loops over all detections.
struct FlatDetection {
  RowMat3 R = RowMat3::Identity();  // rotation of T_C_H (row-major: each camera coordinate is a row · x)
  Vec3 t = Vec3::Zero();            // m, translation of T_C_H
  Vec2 d = Vec2::Zero();            // px, the detection relative to the principal point
  double w0 = 1.0;                  // tip probability at u = 0
  double omw0 = 0.0;                // 1 − w0, computed without cancellation
  double log_max = 0.0;             // log(a + b) = max over x of log p(d | x, c)
  double h_far = 0.0;               // cost when the tip term vanishes (log(a + b) − log b)
  double u_far = 0.0;               // beyond this u the tip term is below double precision
};

// T_c(x) − d_i: the tip x projected through configuration c_i and the pinhole camera, compared with d_i.
struct ImageError {
  double xn = 0.0;  // X/Z of x in the camera frame
  double yn = 0.0;  // Y/Z
  double iz = 0.0;  // 1/Z, 1/m
  double ex = 0.0;  // px, T_c(x) − d_i along u
  double ey = 0.0;  // px, along v
};

// The per-detection projection, the one place T_c(x) is computed; nullopt when x is not in front of
// the camera.
inline std::optional<ImageError> imageError(const FlatDetection& det, double f, const Vec3& x) noexcept {
  const RowMat3& R = det.R;
  const double X = R(0, 0) * x[0] + R(0, 1) * x[1] + R(0, 2) * x[2] + det.t[0];
  const double Y = R(1, 0) * x[0] + R(1, 1) * x[1] + R(1, 2) * x[2] + det.t[1];
  const double Z = R(2, 0) * x[0] + R(2, 1) * x[1] + R(2, 2) * x[2] + det.t[2];
  if (!(Z > kMinDepth)) return std::nullopt;
  ImageError e;
  e.iz = 1.0 / Z;
  e.xn = X * e.iz;
  e.yn = Y * e.iz;
  e.ex = f * e.xn - det.d[0];
  e.ey = f * e.yn - det.d[1];
  return e;
}

// E = ∂T_c/∂x = (f/Z) [r0 − (X/Z) r2; r1 − (Y/Z) r2], r_k the rows of R.
inline Eigen::Matrix<double, 2, 3> projectionJacobian(const FlatDetection& det, double f,
                                                      const ImageError& e) noexcept {
  Eigen::Matrix<double, 2, 3> E = det.R.topRows<2>();
  E.row(0) -= e.xn * det.R.row(2);
  E.row(1) -= e.yn * det.R.row(2);
  E *= f * e.iz;
  return E;
}

// One detection's term of the objective at x.
struct DetectionTerm {
  ImageError e;           // meaningful when in_front
  bool in_front = false;  // x projects into the image of this detection
  double h = 0.0;         // cost h = log max_d p − log p(d_i | x, c_i) ≥ 0
  double w = 0.0;         // posterior probability that d_i is a detection of the tip
};

// What derivatives() needs of a detection's term, kept by cost().
struct CachedTerm {
  ImageError e;    // meaningful when w >= kMinWeight
  double w = 0.0;  // posterior tip probability
};
}  // namespace

// Per detection, with e = T_c(x) − d and u = ‖e‖² / (2σ_t²), Eq. 9.1 reads
//   log p = log(a e^{−u} + b),  a = (1 − m)/(2πσ_t²),  b = m N(0, σ_f² I)(d),
// and the cost h(u) = log(a + b) − log p ≥ 0 satisfies h(0) = 0, h'(u) = w(u), the posterior tip
// probability. The residual r = φ(u) e with φ² = h / (u σ_t²) has ½‖r‖² = h exactly and is smooth
// at e = 0 (φ → √w(0)/σ_t), so Levenberg-Marquardt minimises −(Eq. 9.5) itself.
struct TipObjective::Data {
  double f = 1.0, uc = 0.0, vc = 0.0;
  double sigma2 = 25.0;  // σ_t²
  double log_a = 0.0;    // log((1 − m) / (2πσ_t²))
  TipLikelihoodParams lp;
  PositionPriorParams prior;
  std::vector<FlatDetection> det;
  double sum_log_max = 0.0;  // Σ_i log_max
  double sum_log_b = 0.0;    // Σ_i log b_i: all detections false
  // Contiguous columns for the vectorised part of setObservations (load-time scratch).
  std::vector<double> log_b, w0, omw0, log_max, h_far, u_far;
  // The image errors and tip probabilities of the last cost() evaluation, read by derivatives() at the
  // same x: a pass of its own keeps the derivative accumulators out of the loop that calls exp and log.
  mutable Vec3 cache_x = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  mutable std::vector<CachedTerm> cache;
  mutable double cache_cost = 0.0;        // Σ h_i at cache_x
  mutable std::vector<double> scratch_u;  // u of every detection, between the two passes

  int n() const noexcept { return static_cast<int>(det.size()); }

  double uOf(const ImageError& e) const noexcept { return (e.ex * e.ex + e.ey * e.ey) / (2.0 * sigma2); }

  // Eq. 9.1 (§9.1.3)
  // Cost h(u) and tip probability w(u) of a detection: with E = e^{−u} and t = (1 − w0) + w0 E,
  // h = −log t and w = w0 E / t (one exp, one log). h is accurate to ~1e-16 absolute, which is what
  // sums and the derivatives (which use w only) need. u = kBehind: only the false-detection term.
  void costAt(const FlatDetection& k, double u, double& h, double& w) const noexcept {
    if (u > k.u_far || u == kBehind) {
      h = k.h_far;
      w = 0.0;
      return;
    }
    if (k.omw0 == 0.0) {  // m = 0: a pure Gaussian
      h = u;
      w = 1.0;
      return;
    }
    const double E = k.w0 * std::exp(-u);
    const double t = k.omw0 + E;
    h = -std::log(t);
    w = E / t;
  }

  DetectionTerm term(const FlatDetection& k, const Vec3& x) const noexcept {
    DetectionTerm out;
    const std::optional<ImageError> e = imageError(k, f, x);
    if (e) {
      out.e = *e;
      out.in_front = true;
    }
    costAt(k, e ? uOf(*e) : kBehind, out.h, out.w);
    return out;
  }

  // Eq. 9.5 (§9.1.3)
  // −log p(x), the prior's term (position_prior.hpp).
  double priorCost(const Vec3& x) const noexcept {
    const double v = supportViolation(prior, x) / prior.softness;
    return 0.5 * v * v;
  }

  // u of every detection at x into `u` (kBehind where x is behind the camera), and their image
  // errors into `errors` when given. The first of two passes: without calls to exp and log in the
  // loop, the latencies of the projections overlap.
  void projectAll(const Vec3& x, double* u, CachedTerm* errors) const noexcept {
    const int count = n();
    for (int i = 0; i < count; ++i) {
      const std::optional<ImageError> e = imageError(det[i], f, x);
      u[i] = e ? uOf(*e) : kBehind;
      if (errors && e) errors[i].e = *e;
    }
  }

  // Eq. 9.2 (§9.1.3)
  // The detections are independent: the log-likelihood of all of them is the sum over i. With the
  // prior: Σ h_i + prior cost = −(Eq. 9.5) + sum_log_max.
  double totalCost(const Vec3& x) const noexcept {
    double* u = scratch_u.data();
    projectAll(x, u, nullptr);
    double c = 0.0;
    const int count = n();
    for (int i = 0; i < count; ++i) {
      double h, w;
      costAt(det[i], u[i], h, w);
      c += h;
    }
    return c + priorCost(x);
  }

  void clear() noexcept {
    det.clear();
    cache.clear();
    cache_x.setConstant(std::numeric_limits<double>::quiet_NaN());
    sum_log_max = 0.0;
    sum_log_b = 0.0;
  }
};

TipObjective::TipObjective(const vision::CameraIntrinsics& camera, const TipLikelihoodParams& likelihood,
                           const PositionPriorParams& prior)
    : d_(std::make_unique<Data>()) {
  camera.validate();
  likelihood.validate();
  prior.validate();
  d_->f = camera.f;
  d_->uc = camera.uc;
  d_->vc = camera.vc;
  d_->lp = likelihood;
  d_->prior = prior;
  d_->sigma2 = likelihood.sigma_t * likelihood.sigma_t;
  d_->log_a = std::log1p(-likelihood.m) - std::log(2.0 * M_PI * d_->sigma2);
}
TipObjective::~TipObjective() = default;
TipObjective::TipObjective(TipObjective&&) noexcept = default;
TipObjective& TipObjective::operator=(TipObjective&&) noexcept = default;

Status TipObjective::setObservations(const std::vector<TipObservation>& obs) {
  Data& D = *d_;
  const int n = static_cast<int>(obs.size());
  D.cache_x.setConstant(std::numeric_limits<double>::quiet_NaN());
  D.sum_log_max = 0.0;
  D.sum_log_b = 0.0;
  D.det.resize(n);
  D.cache.resize(n);
  for (std::vector<double>* column : {&D.scratch_u, &D.log_b, &D.w0, &D.omw0, &D.log_max, &D.h_far, &D.u_far}) {
    column->resize(n);
  }
  const double log_m = D.lp.m > 0.0 ? std::log(D.lp.m) : -kInf;
  const double log_norm_f = -std::log(2.0 * M_PI * D.lp.sigma_f * D.lp.sigma_f);
  const double inv_2sf2 = 1.0 / (2.0 * D.lp.sigma_f * D.lp.sigma_f);
  // Eq. 9.1 (§9.1.3)
  // Per detection the constants of the mixture: b = m N(0, σ_f² I)(d), w0 = a/(a + b), log(a + b).
  Eigen::Map<Eigen::ArrayXd> lb(D.log_b.data(), n);
  for (int i = 0; i < n; ++i) {
    const TipObservation& o = obs[i];
    if (!o.pixel.allFinite() || !o.T_C_H.linear().allFinite() || !o.T_C_H.translation().allFinite()) {
      D.clear();
      return Status::invalid_input;
    }
    FlatDetection& k = D.det[i];
    k.R = o.T_C_H.linear();
    k.t = o.T_C_H.translation();
    k.d = Vec2(o.pixel.x() - D.uc, o.pixel.y() - D.vc);
    lb[i] = log_m + log_norm_f - (k.d.x() * k.d.x() + k.d.y() * k.d.y()) * inv_2sf2;  // log(m N(0, σ_f² I)(d))
  }
  if (D.lp.m > 0.0) {
    // ρ = b/a: w0 = 1/(1 + ρ), 1 − w0 = ρ/(1 + ρ), log(a + b) = log a + log(1 + ρ) — vectorised;
    // log(1 + ρ) is accurate to ~1e-16 absolute, which is what sums of log-likelihoods need.
    Eigen::Map<Eigen::ArrayXd> w0(D.w0.data(), n), omw0(D.omw0.data(), n), log_max(D.log_max.data(), n),
        h_far(D.h_far.data(), n), u_far(D.u_far.data(), n);
    omw0 = (lb - D.log_a).exp();  // ρ, for now
    // log(1 + ρ), for now. ρ ≤ (m/(1 − m)) σ_t²/σ_f² (= 1.1e-3 with the defaults): then the series to
    // ρ⁵ is exact to < 1e-15.
    if (omw0.maxCoeff() < 1e-2) {
      h_far = omw0 * (1.0 - omw0 * (0.5 - omw0 * (1.0 / 3.0 - omw0 * (0.25 - omw0 * 0.2))));
    } else {
      h_far = (1.0 + omw0).log();
    }
    w0 = (1.0 + omw0).inverse();
    omw0 *= w0;  // ρ/(1 + ρ)
    log_max = D.log_a + h_far;
    h_far -= lb - D.log_a;  // log(1 + ρ) − log ρ
    // Beyond u_far, e^{log_a − u} < 1e-17 e^{log_b}: the tip term no longer changes log p.
    u_far = D.log_a - lb + 39.2;
  } else {
    std::fill(D.w0.begin(), D.w0.end(), 1.0);
    std::fill(D.omw0.begin(), D.omw0.end(), 0.0);
    std::fill(D.log_max.begin(), D.log_max.end(), D.log_a);
    std::fill(D.h_far.begin(), D.h_far.end(), kCapCost);
    std::fill(D.u_far.begin(), D.u_far.end(), kInf);
  }
  for (int i = 0; i < n; ++i) {
    FlatDetection& k = D.det[i];
    k.w0 = D.w0[i];
    k.omw0 = D.omw0[i];
    k.log_max = D.log_max[i];
    k.h_far = D.h_far[i];
    k.u_far = D.u_far[i];
    D.sum_log_max += k.log_max;
    D.sum_log_b += D.log_b[i];
  }
  return Status::ok;
}

int TipObjective::size() const noexcept { return d_->n(); }

double TipObjective::logPosterior(const Vec3& x) const noexcept {
  // Eq. 9.3 (§9.1.3)
  // Bayes' rule: log p(x | d, c) = log p(d | x, c) + log p(x, c) − log p(d, c), with
  // p(x, c) = p(x) p(c) and p(c) known.
  // Eq. 9.4 (§9.1.3)
  // Only the maximum matters, so the normaliser p(d, c) is dropped.
  // Eq. 9.5 (§9.1.3)
  // log p(x) + Σ_i log p(d_i | x, c_i) = Σ_i log max_d p(d | x, c_i) − (Σ h_i + prior cost).
  return d_->sum_log_max - d_->totalCost(x);
}

double TipObjective::logPosteriorSample(const Vec3& x, int count) const noexcept {
  const Data& D = *d_;
  const int n = D.n();
  if (count >= n || count < 1) return logPosterior(x);
  double bound = 0.0, c = 0.0;
  for (int k = 0; k < count; ++k) {
    const FlatDetection& det = D.det[static_cast<int>(static_cast<long>(k) * n / count)];
    bound += det.log_max;
    c += D.term(det, x).h;
  }
  return bound - c - D.priorCost(x);
}

double TipObjective::rankingCost(const Vec3& x, int count) const noexcept {
  const Data& D = *d_;
  const int n = D.n();
  const int m = count >= n || count < 1 ? n : count;
  const double inv = 1.0 / (2.0 * D.sigma2);
  double c = 0.0;
  for (int k = 0; k < m; ++k) {
    const FlatDetection& det = D.det[static_cast<int>(static_cast<long>(k) * n / m)];
    const std::optional<ImageError> e = imageError(det, D.f, x);
    c += e ? std::min((e->ex * e->ex + e->ey * e->ey) * inv, det.h_far) : det.h_far;
  }
  return c;
}

double TipObjective::logLikelihoodBound() const noexcept { return d_->sum_log_max; }

double TipObjective::allFalseLogLikelihood() const noexcept { return d_->sum_log_b; }

void TipObjective::tipProbabilities(const Vec3& x, double* w) const noexcept {
  const Data& D = *d_;
  if (!(x == D.cache_x)) cost(x);
  for (int i = 0; i < D.n(); ++i) w[i] = D.cache[i].w;
}

int TipObjective::residualCount() const noexcept { return 2 * d_->n() + 1 + static_cast<int>(d_->prior.body.size()); }

void TipObjective::residuals(const Vec3& x, double* r, double* J) const noexcept {
  const Data& D = *d_;
  const int n = D.n();
  const int nr = residualCount();
  for (int i = 0; i < n; ++i) {
    const FlatDetection& det = D.det[i];
    const DetectionTerm k = D.term(det, x);
    if (!k.in_front) {  // behind the camera: a constant residual
      r[2 * i] = std::sqrt(2.0 * k.h);
      r[2 * i + 1] = 0.0;
      if (J) {
        for (int col = 0; col < 3; ++col) J[2 * i + col * nr] = J[2 * i + 1 + col * nr] = 0.0;
      }
      continue;
    }
    const double ex = k.e.ex, ey = k.e.ey, h = k.h, w = k.w;
    const double u = D.uOf(k.e);
    const double w0 = det.w0;
    double h_over_u, kappa;  // h/u and (w u − h)/u²
    if (u < kSmallU) {
      const double v = w0 * (1.0 - w0);
      h_over_u = w0 - 0.5 * v * u + v * (1.0 - 2.0 * w0) * u * u / 6.0;
      kappa = -0.5 * v + v * (1.0 - 2.0 * w0) * u / 3.0;
    } else {
      h_over_u = h / u;
      kappa = (w - h_over_u) / u;
    }
    const double phi = std::sqrt(h_over_u / D.sigma2);
    r[2 * i] = phi * ex;
    r[2 * i + 1] = phi * ey;
    if (!J) continue;
    // dr/de = φ I + κ/(2φσ⁴) e eᵀ; de/dx = E.
    const double beta = phi > 1e-150 ? kappa / (2.0 * phi * D.sigma2 * D.sigma2) : 0.0;
    const double m00 = phi + beta * ex * ex, m01 = beta * ex * ey, m11 = phi + beta * ey * ey;
    const Eigen::Matrix<double, 2, 3> E = projectionJacobian(det, D.f, k.e);
    for (int col = 0; col < 3; ++col) {
      J[2 * i + col * nr] = m00 * E(0, col) + m01 * E(1, col);
      J[2 * i + 1 + col * nr] = m01 * E(0, col) + m11 * E(1, col);
    }
  }
  // Prior residuals: one for the distance limit, one per body capsule.
  const double s = D.prior.softness;
  int row = 2 * n;
  {
    const double norm = x.norm();
    const double far = norm - D.prior.max_distance;
    r[row] = far > 0.0 ? far / s : 0.0;
    if (J) {
      for (int col = 0; col < 3; ++col) J[row + col * nr] = far > 0.0 ? x[col] / (norm * s) : 0.0;
    }
    ++row;
  }
  for (const BodyCapsule& cap : D.prior.body) {
    const Vec3 diff = offsetFromSegment(x, cap.a, cap.b);
    const double dist = diff.norm();
    const double depth = cap.radius - dist;
    r[row] = depth > 0.0 ? depth / s : 0.0;
    if (J) {
      for (int col = 0; col < 3; ++col) {
        J[row + col * nr] = depth > 0.0 && dist > 0.0 ? -diff[col] / (dist * s) : 0.0;
      }
    }
    ++row;
  }
}

double TipObjective::cost(const Vec3& x) const noexcept {
  const Data& D = *d_;
  const int n = D.n();
  // Eq. 9.2 (§9.1.3)
  // The sum of Data::totalCost, keeping each detection's image error and w for derivatives().
  double* u = D.scratch_u.data();
  D.projectAll(x, u, D.cache.data());
  double c = 0.0;
  for (int i = 0; i < n; ++i) {
    double h, w;
    D.costAt(D.det[i], u[i], h, w);
    c += h;
    D.cache[i].w = w;
  }
  D.cache_x = x;
  D.cache_cost = c;
  return c + D.priorCost(x);
}

TipObjective::Derivatives TipObjective::derivatives(const Vec3& x) const noexcept {
  const Data& D = *d_;
  if (!(x == D.cache_x)) cost(x);
  Derivatives out;
  out.cost = D.cache_cost;
  const double is2 = 1.0 / D.sigma2;
  Mat3 H = Mat3::Zero(), F = Mat3::Zero();
  Vec3 g = Vec3::Zero();
  const int n = D.n();
  for (int i = 0; i < n; ++i) {
    const CachedTerm& k = D.cache[i];
    const double w = k.w;
    if (w < kMinWeight) continue;  // detections this improbable add nothing measurable
    if (w > 0.5) ++out.inliers;
    // h(e) with ∂h/∂e = (w/σ²) e and ∂²h/∂e² = (w/σ²) I − (w(1 − w)/σ⁴) e eᵀ (h'' = −w(1 − w) in u).
    const FlatDetection& det = D.det[i];
    const RowMat3& R = det.R;
    const double fz = D.f * k.e.iz;
    const Vec2 e(k.e.ex, k.e.ey);
    const Eigen::Matrix<double, 2, 3> E = projectionJacobian(det, D.f, k.e);
    const Vec3 v = E.transpose() * e;               // Eᵀe
    const Vec3 c = R.topRows<2>().transpose() * e;  // Rᵀ[ex, ey, 0]
    const Vec3 r2 = R.row(2).transpose();
    const double gw = w * is2;
    g += gw * v;
    const Mat3 ee = gw * (E.transpose() * E);
    F += ee;
    // The projection's second derivative contracted with ∂h/∂e:
    // (w/σ²)(f/Z²)[ −(c r2ᵀ + r2 cᵀ) + 2 (ex X/Z + ey Y/Z) r2 r2ᵀ ] = q r2ᵀ + r2 qᵀ.
    const double kp = gw * fz * k.e.iz;
    const double sp = 2.0 * (e.x() * k.e.xn + e.y() * k.e.yn);
    const Vec3 q = kp * (0.5 * sp * r2 - c);
    H.noalias() += ee - (w * (1.0 - w) * is2 * is2) * (v * v.transpose()) + q * r2.transpose() + r2 * q.transpose();
  }
  out.gradient = g;
  out.hessian = H;
  out.fisher = F;
  // Prior: ½ Σ (depth/s)², with its Gauss-Newton Hessian.
  const double s = D.prior.softness;
  out.scoring = out.fisher;
  auto addPrior = [&](double depth, const Vec3& grad_depth) {
    if (!(depth > 0.0)) return;
    out.cost += 0.5 * (depth / s) * (depth / s);
    out.gradient += (depth / (s * s)) * grad_depth;
    const Mat3 gn = (grad_depth * grad_depth.transpose()) / (s * s);
    out.hessian += gn;
    out.scoring += gn;
  };
  const double norm = x.norm();
  if (norm > 0.0) addPrior(norm - D.prior.max_distance, x / norm);
  for (const BodyCapsule& cap : D.prior.body) {
    const Vec3 diff = offsetFromSegment(x, cap.a, cap.b);
    const double dist = diff.norm();
    if (dist > 0.0) addPrior(cap.radius - dist, -diff / dist);
  }
  return out;
}

Mat3 TipObjective::fisherInformation(const Vec3& x, int* inliers) const noexcept {
  const Derivatives d = derivatives(x);
  if (inliers) *inliers = d.inliers;
  return d.fisher;
}

}  // namespace domo::tip
