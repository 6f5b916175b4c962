// The two local refiners of the tip estimate: Ceres TinySolver Levenberg-Marquardt on the analytic
// Newton model, and NLopt's Nelder-Mead (the thesis's SciPy method, §9.1.3). See docs/tip.md.
#include "tip_refiner.hpp"

#include <ceres/tiny_solver.h>
#include <nlopt.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace domo::tip {

namespace {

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

class LevenbergMarquardtRefiner final : public LocalRefiner {
 public:
  explicit LevenbergMarquardtRefiner(const TipEstimatorParams& p) : max_step_(p.max_step) {
    solver_.options.max_num_iterations = p.max_iterations;
    solver_.options.function_tolerance = 1e-6;   // nats
    solver_.options.parameter_tolerance = 1e-8;  // relative step (~2 nm at 0.2 m)
    // Jacobi-scaled gradient g/(1 + √H_ii) ~ √(2 × remaining decrease in nats): 1e-2 leaves ~1e-4
    // nats and ~10 µm to go (Nelder-Mead stops at 0.1 mm).
    solver_.options.gradient_tolerance = 1e-2;
  }

  // Eq. 9.5 (§9.1.3)
  // A local maximum of the log-posterior: the minimum of objective.cost, −(Eq. 9.5) + a constant.
  Result refine(const TipObjective& objective, Vec3& x, TipObjective::Derivatives& at_x) override {
    const Vec3 nan = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    Vec3 derivatives_x = nan, last_x = nan;
    Result out;
    LmFunction fn;
    fn.objective = &objective;
    fn.evaluations = &out.evaluations;
    fn.last = &at_x;
    fn.last_derivatives_x = &derivatives_x;
    fn.last_x = &last_x;
    fn.max_step = max_step_;
    Eigen::Vector3d v = x;
    const auto& summary = solver_.Solve(fn, &v);
    out.iterations = summary.iterations;
    x = v;
    out.has_derivatives = x == derivatives_x;
    return out;
  }

 private:
  double max_step_;
  ceres::TinySolver<LmFunction> solver_;
};

struct NmContext {
  const TipObjective* objective;
  int evaluations;
};

// Eq. 9.5 (§9.1.3)
// −(log p(x) + Σ_i log p(d_i | x, c_i)), minimised by the simplex as the thesis did.
double nmObjective(unsigned, const double* x, double*, void* data) {
  auto* ctx = static_cast<NmContext*>(data);
  ++ctx->evaluations;
  return -ctx->objective->logPosterior(Vec3(x[0], x[1], x[2]));
}

class NelderMeadRefiner final : public LocalRefiner {
 public:
  explicit NelderMeadRefiner(const TipEstimatorParams& p) : p_(p), opt_(nlopt_create(NLOPT_LN_NELDERMEAD, 3)) {
    if (!opt_) throw std::runtime_error("TipEstimator: nlopt_create(LN_NELDERMEAD) failed");
  }
  ~NelderMeadRefiner() override { nlopt_destroy(opt_); }
  NelderMeadRefiner(const NelderMeadRefiner&) = delete;
  NelderMeadRefiner& operator=(const NelderMeadRefiner&) = delete;

  Result refine(const TipObjective& objective, Vec3& x, TipObjective::Derivatives&) override {
    NmContext ctx{&objective, 0};
    nlopt_set_min_objective(opt_, &nmObjective, &ctx);
    nlopt_set_xtol_abs1(opt_, p_.nelder_mead_xtol);
    nlopt_set_ftol_abs(opt_, p_.nelder_mead_ftol);
    nlopt_set_maxeval(opt_, p_.max_evaluations);
    nlopt_set_initial_step1(opt_, p_.nelder_mead_step);
    double v[3] = {x[0], x[1], x[2]};
    double f = 0.0;
    const nlopt_result res = nlopt_optimize(opt_, v, &f);
    if (res > 0 || res == NLOPT_ROUNDOFF_LIMITED) x = Vec3(v[0], v[1], v[2]);
    Result out;
    out.evaluations = ctx.evaluations;
    out.iterations = ctx.evaluations;
    return out;
  }

 private:
  TipEstimatorParams p_;
  nlopt_opt opt_;
};

}  // namespace

std::unique_ptr<LocalRefiner> makeLocalRefiner(const TipEstimatorParams& p) {
  switch (p.refiner) {
    case TipRefiner::ceres_lm: return std::make_unique<LevenbergMarquardtRefiner>(p);
    case TipRefiner::nelder_mead: return std::make_unique<NelderMeadRefiner>(p);
  }
  throw std::invalid_argument("TipEstimatorParams: unknown refiner");
}

}  // namespace domo::tip
