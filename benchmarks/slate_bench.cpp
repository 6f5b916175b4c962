// Slate at the scale of Domo's task-level process (thesis §5.2.3): "This process runs at 50Hz and
// implements roughly 125 threads, 40 wires, 10 arbitrators, and 35 FSAs." BM_SlateDomoScale times
// one 50 Hz cycle of such a process with trivial bodies — the scheduler's own overhead. Budget:
// 20 ms; target under 20 µs (0.1 %).
#include <benchmark/benchmark.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "domo/slate/slate.hpp"

namespace {

using namespace domo;
using namespace domo::slate;

constexpr int kModules = 25;  // 25 modules x 5 threads = 125 threads
constexpr int kThreadsPerModule = 5;
constexpr int kArbitrators = 10;  // one arbitrated wire each, three competing modules
constexpr int kPlainWires = 30;   // + 10 arbitrated = 40 wires
constexpr int kFsas = 35;

// A module of the task-level process: five threads reading one wire and writing another (or an
// arbitrated one), some of them raising a priority, and one or two FSAs cycling through three states.
class TaskModule : public Module {
 public:
  TaskModule(Process& p, int index, std::vector<Wire<double>*>& plain,
             std::vector<Wire<std::array<double, 6>>*>& arbitrated, std::vector<Arbitrator*>& arbs, int fsas,
             int period_ms)
      : Module(p, "Task" + std::to_string(index)) {
    in_ = reads(*plain[static_cast<std::size_t>(index) % plain.size()]);
    if (index < static_cast<int>(plain.size())) out_ = writes(*plain[static_cast<std::size_t>(index)]);
    // Modules 0..29 compete on arbitrator index % 10 and write its wire.
    if (index < 3 * kArbitrators) {
      arb_ = arbs[static_cast<std::size_t>(index % kArbitrators)];
      competes(*arb_, 1.0 + index / kArbitrators);
      boost_ = raises(*arb_, *this, 2.0, "benchmark");
      cmd_ = writes(*arbitrated[static_cast<std::size_t>(index % kArbitrators)]);
    }
    for (int t = 0; t < kThreadsPerModule; ++t) {
      addThread("t" + std::to_string(t), period_ms, [this, t] {
        const double v = *in_;
        if (t == 0 && out_.bound()) out_.write(v + 1.0);
        if (t == 1 && cmd_.bound()) cmd_.write({v, v, v, v, v, v});
        if (t == 2 && arb_ && (++n_ % 7) == 0) boost_.raise();
        sink_ += v;
      });
    }
    for (int f = 0; f < fsas; ++f) {
      Fsa& fsa = addFsa("fsa" + std::to_string(f), period_ms);
      const auto a = fsa.addState("A", [this] { return (++n_ % 5) == 0 ? Fsa::StateId(1) : Fsa::kStay; });
      const auto b = fsa.addState("B", [] { return Fsa::kStay; });
      const auto c = fsa.addState("C", [] { return Fsa::StateId(0); });
      fsa.setTimeout(b, 100, c);
      (void)a;
      if (arb_) fsa.needs(*arb_);
    }
  }
  double sink_ = 0.0;

 private:
  Reader<double> in_;
  Writer<double> out_;
  Writer<std::array<double, 6>> cmd_;
  Arbitrator* arb_ = nullptr;
  Raise boost_;
  unsigned n_ = 0;
};

struct DomoScaleProcess {
  DomoScaleProcess(Clock& clock, int quantum_ms, bool profile) : p(clock, params(quantum_ms, profile)) {
    std::vector<Arbitrator*> arbs;
    std::vector<Wire<std::array<double, 6>>*> arbitrated;
    std::vector<Wire<double>*> plain;
    for (int i = 0; i < kArbitrators; ++i) {
      arbs.push_back(&p.arbitrator("Arb" + std::to_string(i), 100));
      arbitrated.push_back(&p.wire<std::array<double, 6>>("Command" + std::to_string(i), *arbs.back()));
    }
    for (int i = 0; i < kPlainWires; ++i) plain.push_back(&p.wire<double>("Wire" + std::to_string(i)));
    int fsas_left = kFsas;
    for (int m = 0; m < kModules; ++m) {
      const int fsas = m < kFsas - kModules ? 2 : 1;  // 10 modules with two FSAs, 15 with one
      fsas_left -= fsas;
      p.add<TaskModule>(m, plain, arbitrated, arbs, fsas, 20);  // 50 Hz
    }
    if (fsas_left != 0 || p.scheduler().size() != kModules * kThreadsPerModule + kFsas || p.wires().size() != 40 ||
        p.arbitrators().size() != kArbitrators) {
      throw std::logic_error("the benchmark process does not have the §5.2.3 size");
    }
    p.start();
  }
  static ProcessParams params(int quantum_ms, bool profile) {
    ProcessParams params;
    params.quantum_ms = quantum_ms;
    params.profile_objects = profile;
    return params;
  }
  Process p;
};

// One 50 Hz cycle with the thesis's 10 ms quantum: the quantum in which all 160 objects run, and the
// following one in which none is due (commit only). Simulated clock.
void BM_SlateDomoScale(benchmark::State& state) {
  SteppedClock clock;
  DomoScaleProcess d(clock, 10, state.range(0) != 0);
  for (auto _ : state) {
    d.p.runCycle();
    clock.advanceNs(msToNs(10));
    d.p.runCycle();
    clock.advanceNs(msToNs(10));
  }
  state.counters["objects"] = static_cast<double>(d.p.scheduler().size());
  state.counters["trace_events"] = static_cast<double>(d.p.traceBuffer().events().size() + d.p.traceBuffer().dropped());
  state.SetLabel(state.range(0) ? "profiling each object" : "no per-object timing");
}
BENCHMARK(BM_SlateDomoScale)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

// The same with the wall clock (steady_clock reads for the per-object lag and duration), cycles back
// to back without sleeping.
void BM_SlateDomoScaleWallClock(benchmark::State& state) {
  WallClock clock;
  DomoScaleProcess d(clock, 10, state.range(0) != 0);
  for (auto _ : state) {
    d.p.runCycle();
    d.p.runCycle();
  }
  state.SetLabel(state.range(0) ? "profiling each object" : "no per-object timing");
}
BENCHMARK(BM_SlateDomoScaleWallClock)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

// A 20 ms quantum: every cycle is a full 50 Hz cycle.
void BM_SlateDomoScaleQuantum20(benchmark::State& state) {
  SteppedClock clock;
  DomoScaleProcess d(clock, 20, true);
  for (auto _ : state) {
    d.p.runCycle();
    clock.advanceNs(msToNs(20));
  }
}
BENCHMARK(BM_SlateDomoScaleQuantum20)->Unit(benchmark::kMicrosecond);

// Ports: one message through the in-process transport.
void BM_PortSendReceive(benchmark::State& state) {
  struct Msg {
    double v[8];
  };
  LocalTransport bus;
  OutPort<Msg> out(bus, "/bench");
  InPort<Msg> in(bus, "/bench", 64);
  Msg m{};
  for (auto _ : state) {
    out.send(m, 0);
    in.receive(m);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_PortSendReceive);

}  // namespace

BENCHMARK_MAIN();
