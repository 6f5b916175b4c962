// Tip estimation benchmarks (thesis §9.1.3, §9.4): the Eq. 9.5 maximum-likelihood estimate of
// TipEstimator refined with Ceres (TinySolver, analytic Newton model) against Nelder-Mead (NLopt, the
// thesis's method) on the same 300 detections, the obvious Ceres Problem as a peer, and the task prior
// of §9.4.
#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include <cmath>
#include <vector>

#include "domo/tip/task_prior.hpp"
#include "domo/tip/tip_estimator.hpp"
#include "domo/tip/tip_objective.hpp"
#include "domo/tip/synthetic_wrist.hpp"

namespace {

using namespace domo;
using namespace domo::tip;

// The §9.1.4 protocol with the default calibration error: the screwdriver, 300 detections, 5 px
// noise, 50 % false detections (seed 42).
struct Data {
  synthetic::WristRig rig;
  Vec3 tip = synthetic::thesisTools()[7].tip;
  std::vector<TipObservation> obs;
  Vec3 start;  // a start point 1.7 cm from the optimum, for the refinement-only benchmarks
  explicit Data(int n = 300, std::uint64_t seed = 42) {
    Rng rng(seed);
    for (const auto& s : rig.ramp(n, rng)) obs.push_back(synthetic::detectTip(rig, s, tip, {}, rng));
    TipEstimator est(rig.camera().intrinsics());
    start = est.estimate(obs).value.x_H + Vec3(0.01, -0.01, 0.01);
  }
};

const Data& data() {
  static const Data d;
  return d;
}

TipEstimatorParams refinedWith(TipRefiner refiner) {
  TipEstimatorParams p;
  p.refiner = refiner;
  return p;
}

void runEstimate(benchmark::State& state, TipRefiner refiner) {
  const Data& d = data();
  TipEstimator est(d.rig.camera().intrinsics(), refinedWith(refiner));
  Stamped<TipEstimate> r;
  for (auto _ : state) {
    r = est.estimate(d.obs);
    benchmark::DoNotOptimize(r);
  }
  state.counters["evaluations"] = r.value.evaluations;
  state.counters["ranked_starts"] = r.value.ranking_evaluations;
  state.counters["error_mm"] = 1e3 * (r.value.x_H - d.tip).norm();
  state.counters["log_posterior"] = r.value.log_posterior;
  state.counters["ok"] = r.ok();
}

// The full estimate: start points, refinement, determinacy check.
void BM_TipMleCeres(benchmark::State& state) { runEstimate(state, TipRefiner::ceres_lm); }
void BM_TipMleNelderMead(benchmark::State& state) { runEstimate(state, TipRefiner::nelder_mead); }
BENCHMARK(BM_TipMleCeres)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TipMleNelderMead)->Unit(benchmark::kMicrosecond);

void runRefine(benchmark::State& state, TipRefiner refiner) {
  const Data& d = data();
  TipEstimator est(d.rig.camera().intrinsics(), refinedWith(refiner));
  Stamped<TipEstimate> r;
  for (auto _ : state) {
    r = est.refineFrom(d.obs, d.start);
    benchmark::DoNotOptimize(r);
  }
  state.counters["evaluations"] = r.value.evaluations;
  state.counters["error_mm"] = 1e3 * (r.value.x_H - d.tip).norm();
  state.counters["log_posterior"] = r.value.log_posterior;
}

// The local refinement alone from the same start point.
void BM_TipRefineCeres(benchmark::State& state) { runRefine(state, TipRefiner::ceres_lm); }
void BM_TipRefineNelderMead(benchmark::State& state) { runRefine(state, TipRefiner::nelder_mead); }
BENCHMARK(BM_TipRefineCeres)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TipRefineNelderMead)->Unit(benchmark::kMicrosecond);

// Peer: the obvious Ceres form — a Problem with one residual block per detection, the 2D
// reprojection error over σ_t, and the mixture of Eq. 9.1 as a per-detection LossFunction,
// ρ(s) = −2 log(w0 e^{−s/2} + 1 − w0), solved with Levenberg-Marquardt (dense QR).
struct Reprojection {
  Reprojection(const TipObservation& o, const vision::CameraIntrinsics& k, double sigma)
      : d(o.pixel), T(o.T_C_H), f(k.f), uc(k.uc), vc(k.vc), s(sigma) {}
  template <typename T_>
  bool operator()(const T_* x, T_* r) const {
    const Eigen::Matrix<T_, 3, 1> p =
        T.linear().cast<T_>() * Eigen::Map<const Eigen::Matrix<T_, 3, 1>>(x) + T.translation().cast<T_>();
    r[0] = (T_(f) * p[0] / p[2] + T_(uc) - T_(d.x())) / T_(s);
    r[1] = (T_(f) * p[1] / p[2] + T_(vc) - T_(d.y())) / T_(s);
    return true;
  }
  Vec2 d;
  Iso3 T;
  double f, uc, vc, s;
};

class MixtureLoss : public ceres::LossFunction {
 public:
  explicit MixtureLoss(double w0) : w0_(w0) {}
  void Evaluate(double s, double rho[3]) const override {
    const double e = w0_ * std::exp(-0.5 * s);
    const double t = e + (1.0 - w0_);
    const double w = e / t;
    rho[0] = -2.0 * std::log(t);
    rho[1] = w;
    rho[2] = -0.5 * w * (1.0 - w);
  }

 private:
  double w0_;
};

void BM_TipRefineCeresProblemPeer(benchmark::State& state) {
  const Data& d = data();
  const auto k = d.rig.camera().intrinsics();
  const TipLikelihoodParams lp;
  const double log_a = std::log1p(-lp.m) - std::log(2 * M_PI * lp.sigma_t * lp.sigma_t);
  double x[3];
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (const auto& o : d.obs) {
    const Vec2 c = o.pixel - Vec2(k.uc, k.vc);
    const double log_b =
        std::log(lp.m) - c.squaredNorm() / (2 * lp.sigma_f * lp.sigma_f) - std::log(2 * M_PI * lp.sigma_f * lp.sigma_f);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Reprojection, 2, 3>(new Reprojection(o, k, lp.sigma_t)),
                             new MixtureLoss(1.0 / (1.0 + std::exp(log_b - log_a))), x);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  for (auto _ : state) {
    x[0] = d.start.x();
    x[1] = d.start.y();
    x[2] = d.start.z();
    ceres::Solve(so, &problem, &summary);
    benchmark::DoNotOptimize(x);
  }
  state.counters["iterations"] = static_cast<double>(summary.iterations.size());
  state.counters["error_mm"] = 1e3 * (Vec3(x[0], x[1], x[2]) - d.tip).norm();
}
BENCHMARK(BM_TipRefineCeresProblemPeer)->Unit(benchmark::kMicrosecond);

// One evaluation of Eq. 9.5 over the 300 detections.
void BM_TipObjective300(benchmark::State& state) {
  const Data& d = data();
  TipObjective obj(d.rig.camera().intrinsics(), {}, {});
  if (obj.setObservations(d.obs) != Status::ok) {
    state.SkipWithError("the detections did not load");
    return;
  }
  Vec3 x = d.tip;
  for (auto _ : state) {
    x.x() += 1e-9;
    benchmark::DoNotOptimize(obj.logPosterior(x));
  }
}
BENCHMARK(BM_TipObjective300)->Unit(benchmark::kMicrosecond);

// §9.4: the task prior from one object's 50 detections (1225 ray pairs): pairs, 2-means, histogram.
void BM_TaskPrior50(benchmark::State& state) {
  const synthetic::WristRig rig;
  const Vec3 tip = synthetic::thesisTaskCategories()[1].objects[0].tip;
  Rng rng(7);
  std::vector<TipObservation> obs;
  for (const auto& s : rig.ramp(50, rng)) obs.push_back(synthetic::detectTip(rig, s, tip, {5.0, 0.3}, rng));
  RayPairStats stats;
  std::size_t bins = 0;
  for (auto _ : state) {
    const TaskPrior prior = TaskPrior::learn("surface_cover", rig.camera().intrinsics(), {obs}, {}, nullptr, &stats);
    bins = prior.occupiedBins();
    benchmark::DoNotOptimize(prior.expectedTip());
  }
  state.counters["pairs"] = static_cast<double>(stats.pairs);
  state.counters["candidates"] = static_cast<double>(stats.accepted);
  state.counters["bins"] = static_cast<double>(bins);
}
BENCHMARK(BM_TaskPrior50)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
