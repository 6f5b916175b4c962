// Safety-layer timing: the per-tick watchdog filter, the HIC formula and the arm speed limits.
#include <benchmark/benchmark.h>

#include "domo/safety/hic.hpp"
#include "domo/safety/safety_monitor.hpp"
#include "domo/safety/speed_limit.hpp"

namespace {

using namespace domo::safety;

void BM_SafetyMonitorFilter(benchmark::State& state) {
  SafetyMonitor monitor;
  domo::actuation::JointArray<domo::actuation::JointCommand> in{}, out{};
  double t = 0.0;
  monitor.commandReceived(t);
  for (auto _ : state) {
    t += 1e-3;
    if (static_cast<long>(t * 1000.0) % 10 == 0) monitor.commandReceived(t);
    benchmark::DoNotOptimize(monitor.filter(t, in, out));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SafetyMonitorFilter);

void BM_HeadInjuryCriterion(benchmark::State& state) {
  HicParams p;
  double v = 0.5;
  for (auto _ : state) {
    benchmark::DoNotOptimize(headInjuryCriterion(p, v));
    v += 1e-9;
  }
}
BENCHMARK(BM_HeadInjuryCriterion);

void BM_ArmSpeedLimitsFromJacobian(benchmark::State& state) {
  ArmJacobian j = ArmJacobian::Random() * 0.3;
  const ArmVector nominal{1.0, 1.0, 1.5, 1.5, 3.0, 3.0};
  for (auto _ : state) {
    benchmark::DoNotOptimize(jointSpeedLimits(j, nominal, 0.84));
    j(0, 0) += 1e-9;
  }
}
BENCHMARK(BM_ArmSpeedLimitsFromJacobian);

}  // namespace

BENCHMARK_MAIN();
