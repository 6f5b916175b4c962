// Eq. 9.1-9.5 (thesis §9.1.3): the tip objective, its square-root least-squares form, and the two
// estimators (Ceres TinySolver Levenberg-Marquardt; NLopt Nelder-Mead). See docs/tip.md.
#include "domo/tip/tip_estimator.hpp"

#include <ceres/tiny_solver.h>
#include <nlopt.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "domo/core/random.hpp"
#include "domo/core/se3.hpp"
#include "domo/tip/ray_geometry.hpp"

namespace domo::tip {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinDepth = 1e-6;       // m, points nearer the focal plane project nowhere
constexpr double kCapCost = 1e6;         // nats, cost of an impossible detection (m = 0, behind camera)
constexpr double kSmallU = 1e-4;         // below this u the residual scale uses its Taylor series
}  // namespace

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
  if (max_iterations < 1) fail("max_iterations must be >= 1");
  if (!(max_step > 0.0)) fail("max_step must be > 0");
  if (max_evaluations < 1) fail("max_evaluations must be >= 1");
  if (!(nelder_mead_step > 0.0)) fail("nelder_mead_step must be > 0");
  if (!(nelder_mead_xtol > 0.0)) fail("nelder_mead_xtol must be > 0");
  if (!(nelder_mead_ftol >= 0.0)) fail("nelder_mead_ftol must be >= 0");
  if (!(min_baseline >= 0.0)) fail("min_baseline must be >= 0");
  if (!(max_stddev > 0.0)) fail("max_stddev must be > 0");
  if (min_inliers < 0) fail("min_inliers must be >= 0");
}

// ---------------------------------------------------------------------------------------------
// TipObjective
//
// Per detection, with e = T_c(x) − d and u = ‖e‖² / (2σ_t²), Eq. 9.1 reads
//   log p = log(a e^{−u} + b),  a = (1 − m)/(2πσ_t²),  b = m N(0, σ_f² I)(d),
// and the cost h(u) = log(a + b) − log p ≥ 0 satisfies h(0) = 0, h'(u) = w(u), the posterior tip
// probability. The residual r = φ(u) e with φ² = h / (u σ_t²) has ½‖r‖² = h exactly and is smooth
// at e = 0 (φ → √w(0)/σ_t), so Levenberg-Marquardt minimises −(Eq. 9.5) itself.
struct TipObjective::Data {
  double f = 1.0, uc = 0.0, vc = 0.0;
  double sigma2 = 25.0;       // σ_t²
  double log_a = 0.0;         // log((1 − m) / (2πσ_t²))
  TipLikelihoodParams lp;
  PositionPriorParams prior;
  int n = 0;
  // Flat per-detection layout.
  std::vector<double> R;        // 9n, row-major rotation of T_C_H
  std::vector<double> t;        // 3n, translation of T_C_H
  std::vector<double> d;        // 2n, detection relative to the principal point
  std::vector<double> log_b;    // n, log(m N_f(d))
  std::vector<double> w0;       // n, tip probability at u = 0
  std::vector<double> omw0;     // n, 1 − w0, computed without cancellation
  std::vector<double> log_max;  // n, log(a + b) = max over x of log p
  std::vector<double> h_far;    // n, cost when the tip term vanishes (log(a + b) − log b)
  std::vector<double> u_far;    // n, beyond this u the tip term is below double precision
  double sum_log_max = 0.0;
  // Scratch of the last cost() evaluation, read by derivatives() at the same x: two passes keep the
  // accumulators out of the loop that calls exp and log.
  mutable Vec3 cache_x = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  mutable std::vector<double> cache;  // 6n: X/Z, Y/Z, 1/Z, ex, ey, w (w < 1e-12: no derivative terms)
  mutable double cache_cost = 0.0;    // Σ h_i at cache_x

  void project(int i, const Vec3& x, double& X, double& Y, double& Z) const noexcept {
    const double* r = &R[9 * i];
    X = r[0] * x[0] + r[1] * x[1] + r[2] * x[2] + t[3 * i];
    Y = r[3] * x[0] + r[4] * x[1] + r[5] * x[2] + t[3 * i + 1];
    Z = r[6] * x[0] + r[7] * x[1] + r[8] * x[2] + t[3 * i + 2];
  }

  // Cost h(u) and tip probability w(u) of detection i: with E = e^{−u} and t = (1 − w0) + w0 E,
  // h = −log t and w = w0 E / t (one exp, one log). h is accurate to ~1e-16 absolute, which is what
  // sums and the derivatives (which use w only) need.
  void costAt(int i, double u, double& h, double& w) const noexcept {
    if (u > u_far[i]) {
      h = h_far[i];
      w = 0.0;
      return;
    }
    if (omw0[i] == 0.0) {  // m = 0: a pure Gaussian
      h = u;
      w = 1.0;
      return;
    }
    const double E = w0[i] * std::exp(-u);
    const double t = omw0[i] + E;
    h = -std::log(t);
    w = E / t;
  }

  double priorCost(const Vec3& x) const noexcept {
    const double v = supportViolation(prior, x) / prior.softness;
    return 0.5 * v * v;
  }

  double detectionCost(int i, const Vec3& x) const noexcept {
    double X, Y, Z;
    project(i, x, X, Y, Z);
    if (!(Z > kMinDepth)) return h_far[i];
    const double iz = f / Z;
    const double ex = X * iz - d[2 * i], ey = Y * iz - d[2 * i + 1];
    double h, w;
    costAt(i, (ex * ex + ey * ey) / (2.0 * sigma2), h, w);
    return h;
  }

  // Σ h_i + prior cost = −(Eq. 9.5) + sum_log_max.
  double cost(const Vec3& x, int) const noexcept {
    double c = 0.0;
    for (int i = 0; i < n; ++i) c += detectionCost(i, x);
    return c + priorCost(x);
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

void TipObjective::setObservations(const std::vector<TipObservation>& obs) {
  Data& D = *d_;
  const int n = static_cast<int>(obs.size());
  D.n = n;
  D.R.resize(9 * n);
  D.t.resize(3 * n);
  D.d.resize(2 * n);
  D.log_b.resize(n);
  D.w0.resize(n);
  D.omw0.resize(n);
  D.log_max.resize(n);
  D.h_far.resize(n);
  D.u_far.resize(n);
  D.cache.resize(6 * n);
  D.cache_x.setConstant(std::numeric_limits<double>::quiet_NaN());
  D.sum_log_max = 0.0;
  const double log_m = D.lp.m > 0.0 ? std::log(D.lp.m) : -kInf;
  const double log_norm_f = -std::log(2.0 * M_PI * D.lp.sigma_f * D.lp.sigma_f);
  const double inv_2sf2 = 1.0 / (2.0 * D.lp.sigma_f * D.lp.sigma_f);
  Eigen::Map<Eigen::ArrayXd> lb(D.log_b.data(), n);
  for (int i = 0; i < n; ++i) {
    const TipObservation& o = obs[i];
    const Mat3 Rm = o.T_C_H.linear();
    const Vec3 tm = o.T_C_H.translation();
    if (!o.pixel.allFinite() || !Rm.allFinite() || !tm.allFinite()) {
      throw std::invalid_argument("TipObjective: observation " + std::to_string(i) + " is not finite");
    }
    double* R = &D.R[9 * i];
    R[0] = Rm(0, 0), R[1] = Rm(0, 1), R[2] = Rm(0, 2);
    R[3] = Rm(1, 0), R[4] = Rm(1, 1), R[5] = Rm(1, 2);
    R[6] = Rm(2, 0), R[7] = Rm(2, 1), R[8] = Rm(2, 2);
    D.t[3 * i] = tm.x();
    D.t[3 * i + 1] = tm.y();
    D.t[3 * i + 2] = tm.z();
    const double dx = o.pixel.x() - D.uc, dy = o.pixel.y() - D.vc;
    D.d[2 * i] = dx;
    D.d[2 * i + 1] = dy;
    lb[i] = log_m + log_norm_f - (dx * dx + dy * dy) * inv_2sf2;  // log(m N(0, σ_f² I)(d))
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
    omw0 *= w0;                          // ρ/(1 + ρ)
    log_max = D.log_a + h_far;
    h_far -= lb - D.log_a;               // log(1 + ρ) − log ρ
    // Beyond u_far, e^{log_a − u} < 1e-17 e^{log_b}: the tip term no longer changes log p.
    u_far = D.log_a - lb + 39.2;
  } else {
    std::fill(D.w0.begin(), D.w0.end(), 1.0);
    std::fill(D.omw0.begin(), D.omw0.end(), 0.0);
    std::fill(D.log_max.begin(), D.log_max.end(), D.log_a);
    std::fill(D.h_far.begin(), D.h_far.end(), kCapCost);
    std::fill(D.u_far.begin(), D.u_far.end(), kInf);
  }
  for (int i = 0; i < n; ++i) D.sum_log_max += D.log_max[i];
}

int TipObjective::size() const noexcept { return d_->n; }

double TipObjective::logPosterior(const Vec3& x) const noexcept {
  return d_->sum_log_max - d_->cost(x, 1);
}

double TipObjective::logPosteriorSample(const Vec3& x, int count) const noexcept {
  const Data& D = *d_;
  if (count >= D.n || count < 1) return logPosterior(x);
  double bound = 0.0, c = 0.0;
  for (int k = 0; k < count; ++k) {
    const int i = static_cast<int>(static_cast<long>(k) * D.n / count);
    bound += D.log_max[i];
    c += D.detectionCost(i, x);
  }
  return bound - c - D.priorCost(x);
}

double TipObjective::rankingCost(const Vec3& x, int count) const noexcept {
  const Data& D = *d_;
  const int m = count >= D.n || count < 1 ? D.n : count;
  const double inv = 1.0 / (2.0 * D.sigma2);
  double c = 0.0;
  for (int k = 0; k < m; ++k) {
    const int i = static_cast<int>(static_cast<long>(k) * D.n / m);
    double X, Y, Z;
    D.project(i, x, X, Y, Z);
    if (!(Z > kMinDepth)) {
      c += D.h_far[i];
      continue;
    }
    const double iz = D.f / Z;
    const double ex = X * iz - D.d[2 * i], ey = Y * iz - D.d[2 * i + 1];
    c += std::min((ex * ex + ey * ey) * inv, D.h_far[i]);
  }
  return c;
}

double TipObjective::logLikelihoodBound() const noexcept { return d_->sum_log_max; }

int TipObjective::residualCount() const noexcept {
  return 2 * d_->n + 1 + static_cast<int>(d_->prior.body.size());
}

void TipObjective::residuals(const Vec3& x, double* r, double* J) const noexcept {
  const Data& D = *d_;
  const int n = D.n;
  const int nr = residualCount();
  for (int i = 0; i < n; ++i) {
    double c[8];
    {
      double X, Y, Z;
      D.project(i, x, X, Y, Z);
      if (!(Z > kMinDepth)) {
        c[7] = 0.0;
        c[5] = D.h_far[i];
        c[6] = 0.0;
      } else {
        const double iz = 1.0 / Z;
        c[0] = X * iz;
        c[1] = Y * iz;
        c[2] = iz;
        c[3] = D.f * c[0] - D.d[2 * i];
        c[4] = D.f * c[1] - D.d[2 * i + 1];
        double h, w;
        D.costAt(i, (c[3] * c[3] + c[4] * c[4]) / (2.0 * D.sigma2), h, w);
        c[5] = h;
        c[6] = w;
        c[7] = 1.0;
      }
    }
    if (c[7] == 0.0) {  // behind the camera: a constant residual
      r[2 * i] = std::sqrt(2.0 * c[5]);
      r[2 * i + 1] = 0.0;
      if (J) {
        for (int k = 0; k < 3; ++k) J[2 * i + k * nr] = J[2 * i + 1 + k * nr] = 0.0;
      }
      continue;
    }
    const double ex = c[3], ey = c[4], h = c[5], w = c[6];
    const double u = (ex * ex + ey * ey) / (2.0 * D.sigma2);
    const double w0 = D.w0[i];
    double h_over_u, k;  // h/u and (w u − h)/u²
    if (u < kSmallU) {
      const double v = w0 * (1.0 - w0);
      h_over_u = w0 - 0.5 * v * u + v * (1.0 - 2.0 * w0) * u * u / 6.0;
      k = -0.5 * v + v * (1.0 - 2.0 * w0) * u / 3.0;
    } else {
      h_over_u = h / u;
      k = (w - h_over_u) / u;
    }
    const double phi = std::sqrt(h_over_u / D.sigma2);
    r[2 * i] = phi * ex;
    r[2 * i + 1] = phi * ey;
    if (!J) continue;
    // dr/de = φ I + k/(2φσ⁴) e eᵀ; de/dx = (f/Z) [1 0 −X/Z; 0 1 −Y/Z] R.
    const double beta = phi > 1e-150 ? k / (2.0 * phi * D.sigma2 * D.sigma2) : 0.0;
    const double m00 = phi + beta * ex * ex, m01 = beta * ex * ey, m11 = phi + beta * ey * ey;
    const double fz = D.f * c[2], xn = c[0], yn = c[1];
    const double* Rr = &D.R[9 * i];
    for (int col = 0; col < 3; ++col) {
      const double e0 = fz * (Rr[col] - xn * Rr[6 + col]);
      const double e1 = fz * (Rr[3 + col] - yn * Rr[6 + col]);
      J[2 * i + col * nr] = m00 * e0 + m01 * e1;
      J[2 * i + 1 + col * nr] = m01 * e0 + m11 * e1;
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
    const Vec3 ab = cap.b - cap.a;
    const double len2 = ab.squaredNorm();
    const double sp = len2 > 0.0 ? std::clamp((x - cap.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Vec3 diff = x - (cap.a + sp * ab);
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
  double* cache = D.cache.data();
  double c = 0.0;
  for (int i = 0; i < D.n; ++i) {
    double* k = cache + 6 * i;
    double X, Y, Z;
    D.project(i, x, X, Y, Z);
    if (!(Z > kMinDepth)) {
      k[5] = 0.0;
      c += D.h_far[i];
      continue;
    }
    const double iz = 1.0 / Z;
    const double xn = X * iz, yn = Y * iz;
    const double ex = D.f * xn - D.d[2 * i], ey = D.f * yn - D.d[2 * i + 1];
    double h, w;
    D.costAt(i, (ex * ex + ey * ey) / (2.0 * D.sigma2), h, w);
    c += h;
    k[5] = w;
    if (w < 1e-12) continue;  // no derivative terms (see derivatives())
    k[0] = xn;
    k[1] = yn;
    k[2] = iz;
    k[3] = ex;
    k[4] = ey;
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
  const double* cache = D.cache.data();
  for (int i = 0; i < D.n; ++i) {
    const double* k = cache + 6 * i;
    const double w = k[5];
    if (w < 1e-12) continue;  // detections this improbable add nothing measurable
    if (w > 0.5) ++out.inliers;
    // h(e) with ∂h/∂e = (w/σ²) e and ∂²h/∂e² = (w/σ²) I − (w(1 − w)/σ⁴) e eᵀ (h'' = −w(1 − w) in u).
    const double xn = k[0], yn = k[1], iz = k[2], fz = D.f * iz;
    const Vec2 e(k[3], k[4]);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(&D.R[9 * i]);
    // E = ∂T_c/∂x = (f/Z) [r0 − (X/Z) r2; r1 − (Y/Z) r2], r_k the rows of R.
    Eigen::Matrix<double, 2, 3> E = R.topRows<2>();
    E.row(0) -= xn * R.row(2);
    E.row(1) -= yn * R.row(2);
    E *= fz;
    const Vec3 v = E.transpose() * e;               // Eᵀe
    const Vec3 c = R.topRows<2>().transpose() * e;  // Rᵀ[ex, ey, 0]
    const Vec3 r2 = R.row(2).transpose();
    const double gw = w * is2;
    g += gw * v;
    const Mat3 ee = gw * (E.transpose() * E);
    F += ee;
    // The projection's second derivative contracted with ∂h/∂e:
    // (w/σ²)(f/Z²)[ −(c r2ᵀ + r2 cᵀ) + 2 (ex X/Z + ey Y/Z) r2 r2ᵀ ] = q r2ᵀ + r2 qᵀ.
    const double kp = gw * fz * iz;
    const double sp = 2.0 * (e.x() * xn + e.y() * yn);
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
    const Vec3 ab = cap.b - cap.a;
    const double len2 = ab.squaredNorm();
    const double sp = len2 > 0.0 ? std::clamp((x - cap.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Vec3 diff = x - (cap.a + sp * ab);
    const double dist = diff.norm();
    if (dist > 0.0) addPrior(cap.radius - dist, -diff / dist);
  }
  return out;
}

Mat3 TipObjective::fisherInformation(const Vec3& x, int* inliers) const noexcept {
  const Data& D = *d_;
  Mat3 I = Mat3::Zero();
  int count = 0;
  for (int i = 0; i < D.n; ++i) {
    double X, Y, Z;
    D.project(i, x, X, Y, Z);
    if (!(Z > kMinDepth)) continue;
    const double iz = 1.0 / Z;
    const double ex = D.f * X * iz - D.d[2 * i], ey = D.f * Y * iz - D.d[2 * i + 1];
    double h, w;
    D.costAt(i, (ex * ex + ey * ey) / (2.0 * D.sigma2), h, w);
    if (w > 0.5) ++count;
    if (w <= 0.0) continue;
    Eigen::Matrix<double, 2, 3> P;
    P << D.f * iz, 0.0, -D.f * X * iz * iz, 0.0, D.f * iz, -D.f * Y * iz * iz;
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(&D.R[9 * i]);
    const Eigen::Matrix<double, 2, 3> E = P * R;
    I.noalias() += (w / D.sigma2) * E.transpose() * E;
  }
  if (inliers) *inliers = count;
  return I;
}

// ---------------------------------------------------------------------------------------------
// The shared estimation protocol; the local refinement is the only difference between the two.

namespace {

struct Candidate {
  Vec3 x;
  double score;   // −rankingCost on the sample (higher is better)
  bool prior;
};

// ceres::TinySolver adaptor. TinySolver uses only ½‖r‖², Jᵀr and JᵀJ, so the functor hands it a
// 4-row system with the same three quantities instead of the 2n rows of the square-root form:
//   J = Λ^{1/2} Vᵀ (3 rows) and a zero row, r = [Λ^{−1/2} Vᵀ g; √(2c − ‖Λ^{−1/2} Vᵀ g‖²)],
// with V Λ Vᵀ the analytic Hessian of the cost c (or, where that is not positive definite, the
// Fisher-scoring matrix), g its gradient. The Levenberg-Marquardt steps are then damped Newton
// steps on the exact objective, accepted or rejected on its exact value.
struct LmFunction {
  using Scalar = double;
  enum { NUM_RESIDUALS = 4, NUM_PARAMETERS = 3 };
  const TipObjective* objective = nullptr;
  int* evaluations = nullptr;                 // evaluations of Eq. 9.5 over all detections
  TipObjective::Derivatives* last = nullptr;  // derivatives of the latest Jacobian call ...
  Vec3* last_derivatives_x = nullptr;         // ... and where they were taken
  Vec3* last_x = nullptr;                     // the latest x evaluated
  double max_step = 0.02;                     // m, longest undamped step
  bool operator()(const double* x, double* r, double* J) const {
    // A trial point costs one evaluation of Eq. 9.5; the Jacobian call that follows an accepted step
    // reuses it (TipObjective keeps the per-detection terms of its last evaluation).
    const Vec3 v(x[0], x[1], x[2]);
    if (!J) {
      ++*evaluations;
      *last_x = v;
      r[0] = r[1] = r[2] = 0.0;
      r[3] = std::sqrt(2.0 * std::max(0.0, objective->cost(v)));
      return true;
    }
    if (!(v == *last_x)) ++*evaluations;
    *last_x = v;
    *last = objective->derivatives(v);
    *last_derivatives_x = v;
    const TipObjective::Derivatives& d = *last;
    // Newton where the objective is convex; Fisher scoring (always positive semi-definite) where
    // it is not, e.g. from a start point among the concave tails of the mixture.
    Eigen::SelfAdjointEigenSolver<Mat3> eig;
    eig.computeDirect(d.hessian);
    if (!(eig.eigenvalues()[0] > 0.0)) eig.computeDirect(d.scoring);
    Vec3 lambda = eig.eigenvalues().cwiseAbs();
    const double floor = 1e-4 * std::max(lambda.maxCoeff(), 1e-12);
    lambda = lambda.cwiseMax(floor);
    const Vec3 gv = eig.eigenvectors().transpose() * d.gradient;
    Vec3 rc = gv.cwiseQuotient(lambda.cwiseSqrt());
    const double two_c = 2.0 * std::max(0.0, d.cost);
    // Scaling the model up shortens the undamped step: to at most max_step (a trust region in
    // metres: the mixture is far from quadratic beyond a few σ_t), and so that the model's decrease
    // ½ gᵀH⁻¹g stays within the cost itself (the fourth residual must be real).
    const double step = gv.cwiseQuotient(lambda).norm();
    double scale = std::max(1.0, step / max_step);
    if (rc.squaredNorm() > scale * two_c && two_c > 0.0) scale = rc.squaredNorm() / two_c;
    rc /= std::sqrt(scale);
    const Mat3 Jc = (lambda * scale).cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
    for (int k = 0; k < 3; ++k) r[k] = rc[k];
    r[3] = std::sqrt(std::max(0.0, two_c - rc.squaredNorm()));
    for (int col = 0; col < 3; ++col) {
      for (int row = 0; row < 3; ++row) J[row + 4 * col] = Jc(row, col);
      J[3 + 4 * col] = 0.0;
    }
    return true;
  }
};

struct NmContext {
  const TipObjective* objective;
  int evaluations;
};

double nmObjective(unsigned, const double* x, double*, void* data) {
  auto* ctx = static_cast<NmContext*>(data);
  ++ctx->evaluations;
  return -ctx->objective->logPosterior(Vec3(x[0], x[1], x[2]));
}

class EstimatorCore {
 public:
  EstimatorCore(const vision::CameraIntrinsics& camera, const TipEstimatorParams& p)
      : camera_(camera), p_((p.validate(), p)), full_(camera, p.likelihood, p.prior) {}
  virtual ~EstimatorCore() = default;

  const TipEstimatorParams& params() const noexcept { return p_; }

  Stamped<TipEstimate> estimate(const std::vector<TipObservation>& obs, const std::optional<Vec3>& x_q,
                                double stamp) {
    TipEstimate est;
    if (x_q && !x_q->allFinite()) return {stamp, Status::invalid_input, est};
    const Status prepared = prepare(obs, est);
    if (prepared != Status::ok) return {stamp, prepared, est};
    const int n = est.detections;
    const int ns = p_.seed_score_detections;

    // Start points: x_q (§9.5.2), then ray pairs (§9.4.1) ranked by the MSAC score on a sample.
    candidates_.clear();
    if (x_q) candidates_.push_back({*x_q, -full_.rankingCost(*x_q, ns), true});
    int ranking = x_q ? 1 : 0;
    Rng rng(p_.seed);
    const vision::PinholeCamera& cam = camera_;
    for (int pass = 0; pass < 2 && ranking == (x_q ? 1 : 0); ++pass) {
      // The second pass, only when the first found nothing, accepts any pair of distinct views.
      const double cos_min = std::cos(pass == 0 ? p_.seed_min_rotation : 0.0);
      const double max_dist = pass == 0 ? p_.seed_max_ray_distance : 5.0 * p_.seed_max_ray_distance;
      int found = 0;
      for (int a = 0; a < p_.seed_attempts && found < p_.seed_pairs; ++a) {
        const std::uint64_t bits = rng.engine()();  // both indices from one draw
        const int i = static_cast<int>((bits >> 32) % static_cast<std::uint64_t>(n));
        const int j = static_cast<int>((bits & 0xffffffffu) % static_cast<std::uint64_t>(n));
        if (i == j) continue;
        const Mat3& Ri = obs[i].T_C_H.linear();
        const Mat3& Rj = obs[j].T_C_H.linear();
        if (0.5 * (Ri.cwiseProduct(Rj).sum() - 1.0) > cos_min) continue;  // cos of the relative rotation
        // Unnormalised directions: closestPointsBetweenRays does not need unit vectors.
        const auto& k = cam.intrinsics();
        const Ray ri{origins_[i], Ri.transpose() * Vec3((obs[i].pixel.x() - k.uc) / k.f, (obs[i].pixel.y() - k.vc) / k.f, 1.0)};
        const Ray rj{origins_[j], Rj.transpose() * Vec3((obs[j].pixel.x() - k.uc) / k.f, (obs[j].pixel.y() - k.vc) / k.f, 1.0)};
        const auto c = closestPointsBetweenRays(ri, rj);
        if (!c || c->distance > max_dist || supportViolation(p_.prior, c->midpoint) > 0.0) continue;
        candidates_.push_back({c->midpoint, -full_.rankingCost(c->midpoint, ns), false});
        ++ranking;
        ++found;
      }
    }
    est.ranking_evaluations = ranking;
    if (candidates_.empty()) return {stamp, Status::no_estimate, est};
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
    double best = -kInf;
    TipObjective::Derivatives at_best;
    for (const Candidate& s : starts_) {
      const TipObjective::Derivatives d = refineAndMeasure(s.x, est);
      const double lp = full_.logLikelihoodBound() - d.cost;
      if (lp > best) {
        best = lp;
        at_best = d;
        est.x_H = refined_;
        est.from_prior = s.prior;
      }
    }
    return {stamp, finish(est, best, at_best), est};
  }

  Stamped<TipEstimate> refineFrom(const std::vector<TipObservation>& obs, const Vec3& x0, double stamp) {
    TipEstimate est;
    if (!x0.allFinite()) return {stamp, Status::invalid_input, est};
    const Status prepared = prepare(obs, est);
    if (prepared != Status::ok) return {stamp, prepared, est};
    const TipObjective::Derivatives d = refineAndMeasure(x0, est);
    est.x_H = refined_;
    return {stamp, finish(est, full_.logLikelihoodBound() - d.cost, d), est};
  }

 protected:
  /// Refines x in place; returns true if `at_x` then holds the derivatives at the refined x.
  virtual bool refine(Vec3& x, int& evaluations, int& iterations, TipObjective::Derivatives& at_x) = 0;

  vision::PinholeCamera camera_;
  TipEstimatorParams p_;
  TipObjective full_;

 private:
  // Validates the input, loads the objective and checks for two distinct views (§9.1.4).
  Status prepare(const std::vector<TipObservation>& obs, TipEstimate& est) {
    const int n = static_cast<int>(obs.size());
    est.detections = n;
    try {
      full_.setObservations(obs);  // validates every detection and pose
    } catch (const std::invalid_argument&) {
      return Status::invalid_input;
    }
    if (n < 2) return Status::no_estimate;
    // The focal point, seen from {H}, must move between views.
    origins_.resize(n);
    double baseline = 0.0;
    for (int i = 0; i < n; ++i) {
      origins_[i] = -(obs[i].T_C_H.linear().transpose() * obs[i].T_C_H.translation());
      baseline = std::max(baseline, (origins_[i] - origins_[0]).norm());
    }
    return baseline < p_.min_baseline ? Status::indeterminate : Status::ok;
  }

  // Refines from x0 into refined_ and returns the derivatives there.
  TipObjective::Derivatives refineAndMeasure(const Vec3& x0, TipEstimate& est) {
    refined_ = x0;
    int evals = 0, iters = 0;
    TipObjective::Derivatives d;
    if (!refine(refined_, evals, iters, d)) {
      d = full_.derivatives(refined_);
      ++evals;
    }
    est.evaluations += evals;
    est.iterations += iters;
    ++est.starts;
    return d;
  }

  // Determinacy from the Cramér-Rao bound of the probable detections (§9.1.4).
  Status finish(TipEstimate& est, double log_posterior, const TipObjective::Derivatives& d) const {
    est.log_posterior = log_posterior;
    est.inliers = d.inliers;
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(d.fisher);
    const double lmin = eig.eigenvalues()[0];
    est.worst_stddev = lmin > 0.0 ? 1.0 / std::sqrt(lmin) : kInf;
    if (lmin > 0.0) {
      est.covariance = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
    }
    if (est.inliers < std::max(2, p_.min_inliers)) return Status::no_estimate;
    if (!(est.worst_stddev <= p_.max_stddev)) return Status::indeterminate;
    return Status::ok;
  }

  Vec3 refined_ = Vec3::Zero();
  std::vector<Vec3> origins_;
  std::vector<Candidate> candidates_, starts_;
};

}  // namespace

// ---------------------------------------------------------------------------------------------

struct TipEstimator::Impl final : EstimatorCore {
  using EstimatorCore::EstimatorCore;
  ceres::TinySolver<LmFunction> solver;

  bool refine(Vec3& x, int& evaluations, int& iterations, TipObjective::Derivatives& at_x) override {
    const Vec3 nan = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    Vec3 derivatives_x = nan, last_x = nan;
    LmFunction fn;
    fn.objective = &full_;
    fn.evaluations = &evaluations;
    fn.last = &at_x;
    fn.last_derivatives_x = &derivatives_x;
    fn.last_x = &last_x;
    fn.max_step = p_.max_step;
    solver.options.max_num_iterations = p_.max_iterations;
    solver.options.function_tolerance = 1e-6;     // nats
    solver.options.parameter_tolerance = 1e-8;    // relative step (~2 nm at 0.2 m)
    // Jacobi-scaled gradient g/(1 + √H_ii) ~ √(2 × remaining decrease in nats): 1e-2 leaves ~1e-4
    // nats and ~10 µm to go (Nelder-Mead stops at 0.1 mm).
    solver.options.gradient_tolerance = 1e-2;
    Eigen::Vector3d v = x;
    const auto& summary = solver.Solve(fn, &v);
    iterations = summary.iterations;
    x = v;
    return x == derivatives_x;
  }
};

TipEstimator::TipEstimator(const vision::CameraIntrinsics& camera, const TipEstimatorParams& p)
    : impl_(std::make_unique<Impl>(camera, p)) {}
TipEstimator::~TipEstimator() = default;
TipEstimator::TipEstimator(TipEstimator&&) noexcept = default;
TipEstimator& TipEstimator::operator=(TipEstimator&&) noexcept = default;
const TipEstimatorParams& TipEstimator::params() const noexcept { return impl_->params(); }
Stamped<TipEstimate> TipEstimator::estimate(const std::vector<TipObservation>& obs, const std::optional<Vec3>& x_q,
                                            double stamp) {
  return impl_->estimate(obs, x_q, stamp);
}
Stamped<TipEstimate> TipEstimator::refineFrom(const std::vector<TipObservation>& obs, const Vec3& x0, double stamp) {
  return impl_->refineFrom(obs, x0, stamp);
}

struct NelderMeadTipEstimator::Impl final : EstimatorCore {
  Impl(const vision::CameraIntrinsics& camera, const TipEstimatorParams& p)
      : EstimatorCore(camera, p), opt(nlopt_create(NLOPT_LN_NELDERMEAD, 3)) {
    if (!opt) throw std::runtime_error("NelderMeadTipEstimator: nlopt_create failed");
  }
  ~Impl() override { nlopt_destroy(opt); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  nlopt_opt opt;

  bool refine(Vec3& x, int& evaluations, int& iterations, TipObjective::Derivatives&) override {
    NmContext ctx{&full_, 0};
    nlopt_set_min_objective(opt, &nmObjective, &ctx);
    nlopt_set_xtol_abs1(opt, p_.nelder_mead_xtol);
    nlopt_set_ftol_abs(opt, p_.nelder_mead_ftol);
    nlopt_set_maxeval(opt, p_.max_evaluations);
    nlopt_set_initial_step1(opt, p_.nelder_mead_step);
    double v[3] = {x[0], x[1], x[2]};
    double f = 0.0;
    const nlopt_result res = nlopt_optimize(opt, v, &f);
    if (res > 0 || res == NLOPT_ROUNDOFF_LIMITED) x = Vec3(v[0], v[1], v[2]);
    evaluations = ctx.evaluations;
    iterations = ctx.evaluations;
    return false;
  }
};

NelderMeadTipEstimator::NelderMeadTipEstimator(const vision::CameraIntrinsics& camera, const TipEstimatorParams& p)
    : impl_(std::make_unique<Impl>(camera, p)) {}
NelderMeadTipEstimator::~NelderMeadTipEstimator() = default;
NelderMeadTipEstimator::NelderMeadTipEstimator(NelderMeadTipEstimator&&) noexcept = default;
NelderMeadTipEstimator& NelderMeadTipEstimator::operator=(NelderMeadTipEstimator&&) noexcept = default;
const TipEstimatorParams& NelderMeadTipEstimator::params() const noexcept { return impl_->params(); }
Stamped<TipEstimate> NelderMeadTipEstimator::estimate(const std::vector<TipObservation>& obs,
                                                      const std::optional<Vec3>& x_q, double stamp) {
  return impl_->estimate(obs, x_q, stamp);
}
Stamped<TipEstimate> NelderMeadTipEstimator::refineFrom(const std::vector<TipObservation>& obs, const Vec3& x0,
                                                        double stamp) {
  return impl_->refineFrom(obs, x0, stamp);
}

}  // namespace domo::tip
