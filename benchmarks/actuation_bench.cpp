// DSP-layer timing: one 1 kHz step of the 29-joint controller (target < 2 µs) and one SEA force
// loop. Run with --benchmark_repetitions=5 --benchmark_report_aggregates_only=true for medians.
#include <benchmark/benchmark.h>

#include "domo/actuation/force_loop.hpp"
#include "domo/actuation/joint_controller.hpp"
#include "domo/core/random.hpp"

namespace {

using namespace domo::actuation;

void BM_JointControllerStep29(benchmark::State& state) {
  JointController controller;
  JointArray<JointCommand> cmd{};
  JointArray<JointMeasurement> meas{};
  JointArray<double> gravity{};
  JointArray<JointOutput> out{};
  domo::Rng rng(1000);
  for (std::size_t i = 0; i < domo::body::kJointCount; ++i) {
    cmd[i] = JointCommand{rng.uniform(-1, 1), rng.uniform(0, 1), rng.uniform(-0.05, 0.05), JointMode::angle};
    meas[i] = JointMeasurement{rng.uniform(-1, 1), rng.uniform(-0.5, 0.5), rng.uniform(-0.2, 0.2)};
    gravity[i] = rng.uniform(-0.5, 0.5);
  }
  for (auto _ : state) {
    controller.step(cmd, meas, gravity, out);
    benchmark::DoNotOptimize(out);
    // Perturb the measurement so the work is not loop-invariant.
    meas[0].angle += 1e-9;
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(domo::body::kJointCount));
}
BENCHMARK(BM_JointControllerStep29);

void BM_SeaForceLoop(benchmark::State& state) {
  const JointParams p = domoJointParams(domo::body::Joint::right_elbow_pitch);
  SeaForceLoop loop(p.force, 1e-3, p.sea.max_force);
  double spring = 10.0, desired = 100.0;
  for (auto _ : state) {
    const double f = loop.step(desired, spring);
    benchmark::DoNotOptimize(f);
    spring += 1e-6 * f;  // a trivial plant so the input changes
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SeaForceLoop);

void BM_StepJointSea(benchmark::State& state) {
  const JointParams p = domoJointParams(domo::body::Joint::right_elbow_pitch);
  JointAngleController angle(p.angle, p.max_speed, 1e-3);
  SeaForceLoop force(p.force, 1e-3, p.sea.max_force);
  double last_g = 0.0;
  const JointCommand cmd{0.5, 0.7, 0.0, JointMode::angle};
  JointMeasurement m{0.4, 0.1, 1.0};
  for (auto _ : state) {
    const JointOutput o = stepJoint(p, cmd, m, -1.0, angle, force, last_g);
    benchmark::DoNotOptimize(o);
    m.angle += 1e-9;
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_StepJointSea);

}  // namespace

BENCHMARK_MAIN();
