// domo_bench_sim: real-time factor of the simulated Domo (counter "rtf" = simulated seconds per
// wall second) and the cost of rendering an eye image.
//   * physics alone at 1 kHz (SEA motors + DSP joint controller + safety monitor + the safety
//     invariants + MuJoCo), in the hand-over scene (table, shelf, three objects, the person): target
//     10x or more on one core; and without the invariants (their cost);
//   * physics plus both eye cameras at 30 Hz, 320x240 and 160x120: target 2x or more;
//   * one eye frame rendered and read back, at both sizes.
#include <benchmark/benchmark.h>

#include "domo/core/data_path.hpp"
#include "domo/sim/sim_robot.hpp"

using namespace domo;
using namespace domo::sim;

namespace {

Scenario handoverScene() { return loadScenario(dataPath("sim/scenarios/handover.json")); }

actuation::JointArray<actuation::JointCommand> holdCommands(const SimRobot& r) {
  actuation::JointArray<actuation::JointCommand> c{};
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    c[j] = actuation::JointCommand{r.measurements()[j].angle, 0.6, 0.0, actuation::JointMode::angle};
  }
  c[0].angle = 0.6;
  c[3].angle = 1.0;
  return c;
}

void runSimulation(benchmark::State& state, const Scenario& scenario, const SimParams& params) {
  SimRobot robot(scenario, params);
  const auto c = holdCommands(robot);
  double simulated = 0.0;
  for (auto _ : state) {
    // One simulated second in 10 ms quanta, as a Slate process drives it.
    for (int q = 0; q < 100; ++q) {
      robot.setCommands(c);
      robot.run(0.01);
    }
    simulated += 1.0;
  }
  state.counters["rtf"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["frames"] = static_cast<double>(robot.latestFrameIndex(Eye::right) + 1);
}

void BM_PhysicsOnly(benchmark::State& state) {
  SimParams p;
  p.render_eyes = false;
  runSimulation(state, handoverScene(), p);
}
BENCHMARK(BM_PhysicsOnly)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

// The same without the per-step safety invariants (SimParams::check_invariants): the ratio to
// BM_PhysicsOnly is their cost in the 1 kHz loop.
void BM_PhysicsOnlyNoInvariants(benchmark::State& state) {
  SimParams p;
  p.render_eyes = false;
  p.check_invariants = false;
  runSimulation(state, handoverScene(), p);
}
BENCHMARK(BM_PhysicsOnlyNoInvariants)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

void BM_PhysicsOnlyEmptyWorld(benchmark::State& state) {
  SimParams p;
  p.render_eyes = false;
  runSimulation(state, emptyScenario(), p);
}
BENCHMARK(BM_PhysicsOnlyEmptyWorld)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

void BM_PhysicsAndCameras(benchmark::State& state) {
  SimParams p;
  p.image_width = static_cast<int>(state.range(0));
  p.image_height = static_cast<int>(state.range(1));
  runSimulation(state, handoverScene(), p);
}
BENCHMARK(BM_PhysicsAndCameras)
    ->Args({320, 240})
    ->Args({160, 120})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);

void BM_RenderEyeFrame(benchmark::State& state) {
  SimParams p;
  p.render_eyes = false;
  p.image_width = static_cast<int>(state.range(0));
  p.image_height = static_cast<int>(state.range(1));
  SimRobot robot(handoverScene(), p);
  robot.run(0.1);
  for (auto _ : state) {
    CameraFrame f = robot.renderEye(Eye::right);
    benchmark::DoNotOptimize(f.image.data);
  }
}
BENCHMARK(BM_RenderEyeFrame)->Args({320, 240})->Args({160, 120})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ExternalView(benchmark::State& state) {
  SimParams p;
  p.render_eyes = false;
  SimRobot robot(handoverScene(), p);
  robot.run(0.1);
  for (auto _ : state) benchmark::DoNotOptimize(robot.renderExternal().data);
}
BENCHMARK(BM_ExternalView)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
