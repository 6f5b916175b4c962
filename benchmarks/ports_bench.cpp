// domo_bench_ports: robot-state (sensor_msgs/JointState, 29 joints) round trips and throughput
// between two processes over DdsTransport, beside the same over the bare Cyclone DDS C API (the
// overhead of libdomo's layer, as a ratio) and between two threads over LocalTransport.
//
// Each benchmark iteration is one round trip: a ping carrying a sequence number goes out, the echo
// (the peer process, tests/ports/ports_peer.cpp, or a thread for LocalTransport) sends it back, and
// the iteration ends when that pong is read. Both sides poll (read, else yield), as Slate reads
// ports once per cycle. Counters: rtt_median_us, rtt_p99_us (the one-way latency is about half).
// *Throughput: 16 round trips in flight over reliable topics; items_per_second is messages echoed.
// BM_JointStateCodec: libdomo's own work per message without DDS (port bytes → DDS sample → port
// bytes), the part of the layer's cost that the noisy round trips cannot resolve.
#include <benchmark/benchmark.h>
#include <dds/dds.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "dds_codecs.hpp"
#include "domo/ports/dds_transport.hpp"
#include "domo/ports/messages.hpp"
#include "domo/slate/local_transport.hpp"
#include "peer_process.hpp"
#include "sample_messages.hpp"
#include "sensor_msgs.h"

namespace {

using namespace domo;
using Clock = std::chrono::steady_clock;

constexpr int kWindow = 16;

ports::PortQos benchQos(bool reliable) {
  ports::PortQos q;
  q.reliability = reliable ? ports::Reliability::reliable : ports::Reliability::best_effort;
  q.history_depth = reliable ? 64 : 1;
  return q;
}

void report(benchmark::State& state, std::vector<double>& rtt_us) {
  if (rtt_us.empty()) return;
  std::sort(rtt_us.begin(), rtt_us.end());
  state.counters["rtt_median_us"] = rtt_us[rtt_us.size() / 2];
  state.counters["rtt_p99_us"] = rtt_us[std::min(rtt_us.size() - 1, rtt_us.size() * 99 / 100)];
}

double us(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

// --- LocalTransport: two threads ---------------------------------------------------------------

void localEcho(slate::LocalTransport& t, std::atomic<bool>& stop, std::atomic<bool>& ready) {
  slate::InPort<ports::JointState> in(t, "bench/ping", 64);
  slate::OutPort<ports::JointState> out(t, "bench/pong");
  ready = true;
  auto m = std::make_unique<ports::JointState>();
  while (!stop.load(std::memory_order_relaxed)) {
    if (in.receive(*m)) {
      out.send(*m, in.lastStampNs());
    } else {
      std::this_thread::yield();
    }
  }
}

void BM_LocalRobotStateRoundTrip(benchmark::State& state) {
  slate::LocalTransport t;
  slate::InPort<ports::JointState> pong(t, "bench/pong", 64);
  slate::OutPort<ports::JointState> ping(t, "bench/ping");
  std::atomic<bool> stop{false}, ready{false};
  std::thread echo([&] { localEcho(t, stop, ready); });
  while (!ready) std::this_thread::yield();
  auto m = std::make_unique<ports::JointState>(ports::test::sampleJointState(0));
  auto got = std::make_unique<ports::JointState>();
  std::vector<double> rtt;
  rtt.reserve(static_cast<std::size_t>(state.max_iterations));
  double seq = 0;
  for (auto _ : state) {
    m->position[0] = ++seq;
    const auto t0 = Clock::now();
    ping.send(*m, 0);
    while (!(pong.receive(*got) && got->position[0] == seq)) std::this_thread::yield();
    rtt.push_back(us(Clock::now() - t0));
  }
  stop = true;
  echo.join();
  report(state, rtt);
}

// --- DdsTransport: two processes -----------------------------------------------------------------

struct DdsPingPong {
  explicit DdsPingPong(bool reliable)
      : transport(params()),
        peer({"echo", "90", "bench/ping", "bench/pong", reliable ? "1" : "0", reliable ? "64" : "1"}) {
    transport.setQos("bench/ping", benchQos(reliable));
    transport.setQos("bench/pong", benchQos(reliable));
    ping = std::make_unique<slate::OutPort<ports::JointState>>(transport, "bench/ping");
    pong = std::make_unique<slate::InPort<ports::JointState>>(transport, "bench/pong", reliable ? 64 : 1);
  }
  static ports::DdsTransportParams params() {
    ports::DdsTransportParams p;
    p.domain_id = 90;
    return p;
  }
  /// Send `seq` until its echo is read (a best-effort ping may be lost); false after 5 s.
  bool roundTrip(ports::JointState& m, ports::JointState& got, double seq, double resend_s) {
    m.position[0] = seq;
    ping->send(m, 0);
    auto sent = Clock::now();
    const auto end = sent + std::chrono::seconds(5);
    for (;;) {
      if (pong->receive(got) && got.position[0] == seq) return true;
      const auto now = Clock::now();
      if (now > end) return false;
      if (now - sent > std::chrono::duration<double>(resend_s)) {
        ping->send(m, 0);
        sent = now;
      }
      std::this_thread::yield();
    }
  }
  ports::DdsTransport transport;
  ports::test::PeerProcess peer;
  std::unique_ptr<slate::OutPort<ports::JointState>> ping;
  std::unique_ptr<slate::InPort<ports::JointState>> pong;
};

void BM_DdsRobotStateRoundTrip(benchmark::State& state) {
  DdsPingPong pp(false);
  auto m = std::make_unique<ports::JointState>(ports::test::sampleJointState(0));
  auto got = std::make_unique<ports::JointState>();
  if (!pp.roundTrip(*m, *got, -1, 0.05)) {  // discovery
    state.SkipWithError("no echo from domo_ports_peer");
    return;
  }
  std::vector<double> rtt;
  rtt.reserve(static_cast<std::size_t>(state.max_iterations));
  double seq = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    if (!pp.roundTrip(*m, *got, ++seq, 0.1)) {
      state.SkipWithError("echo lost");
      break;
    }
    rtt.push_back(us(Clock::now() - t0));
  }
  report(state, rtt);
}

void BM_DdsRobotStateThroughput(benchmark::State& state) {
  DdsPingPong pp(true);
  auto m = std::make_unique<ports::JointState>(ports::test::sampleJointState(0));
  auto got = std::make_unique<ports::JointState>();
  if (!pp.roundTrip(*m, *got, -1, 0.05)) {
    state.SkipWithError("no echo from domo_ports_peer");
    return;
  }
  double sent = 0, received = 0;
  for (auto _ : state) {
    while (sent - received < kWindow) {
      m->position[0] = ++sent;
      pp.ping->send(*m, 0);
    }
    while (!pp.pong->receive(*got)) std::this_thread::yield();
    ++received;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// --- the bare Cyclone DDS C API: two processes, no libdomo layer -----------------------------------

struct RawPingPong {
  explicit RawPingPong(bool reliable)
      : peer(
            {"raw-echo", "91", "rt/bench/raw_ping", "rt/bench/raw_pong", reliable ? "1" : "0", reliable ? "64" : "1"}) {
    domain = dds_create_domain(91, ports::loopbackConfig().c_str());
    participant = dds_create_participant(91, nullptr, nullptr);
    const dds_entity_t tp =
        dds_create_topic(participant, &sensor_msgs_msg_dds__JointState__desc, "rt/bench/raw_ping", nullptr, nullptr);
    const dds_entity_t tq =
        dds_create_topic(participant, &sensor_msgs_msg_dds__JointState__desc, "rt/bench/raw_pong", nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_MSECS(100));
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, reliable ? 64 : 1);
    writer = dds_create_writer(participant, tp, q, nullptr);
    reader = dds_create_reader(participant, tq, q, nullptr);
    dds_delete_qos(q);
    // The sample is filled once, as a program without a conversion layer would keep it.
    const ports::JointState m = ports::test::sampleJointState(0);
    for (std::uint32_t i = 0; i < m.count; ++i) names.push_back(m.name[i]);
    for (auto& n : names) name_ptrs.push_back(n.chars.data());
    position.assign(m.position.begin(), m.position.begin() + m.count);
    velocity.assign(m.velocity.begin(), m.velocity.begin() + m.count);
    effort.assign(m.effort.begin(), m.effort.begin() + m.count);
    const auto n = static_cast<uint32_t>(m.count);
    sample.header.frame_id = empty;
    sample.name = {n, n, name_ptrs.data(), false};
    sample.position = {n, n, position.data(), false};
    sample.velocity = {n, n, velocity.data(), false};
    sample.effort = {n, n, effort.data(), false};
  }
  ~RawPingPong() {
    dds_delete(participant);
    dds_delete(domain);
  }
  bool ok() const { return domain > 0 && participant > 0 && writer > 0 && reader > 0; }
  /// Take one pong; its position[0], or NaN if none is waiting.
  bool take(double* seq) {
    void* buf[1] = {nullptr};
    dds_sample_info_t info;
    const dds_return_t n = dds_take(reader, buf, &info, 1, 1);
    if (n <= 0) return false;
    const auto* s = static_cast<const sensor_msgs_msg_dds__JointState_*>(buf[0]);
    const bool valid = info.valid_data && s->position._length > 0;
    if (valid) *seq = s->position._buffer[0];
    dds_return_loan(reader, buf, n);
    return valid;
  }
  void send(double seq) {
    position[0] = seq;
    dds_write(writer, &sample);
  }
  bool roundTrip(double seq, double resend_s) {
    send(seq);
    auto sent = Clock::now();
    const auto end = sent + std::chrono::seconds(5);
    double got = 0;
    for (;;) {
      if (take(&got) && got == seq) return true;
      const auto now = Clock::now();
      if (now > end) return false;
      if (now - sent > std::chrono::duration<double>(resend_s)) {
        send(seq);
        sent = now;
      }
      std::this_thread::yield();
    }
  }
  ports::test::PeerProcess peer;
  dds_entity_t domain = 0, participant = 0, writer = 0, reader = 0;
  std::vector<ports::JointName> names;
  std::vector<char*> name_ptrs;
  std::vector<double> position, velocity, effort;
  char empty[1] = {'\0'};
  sensor_msgs_msg_dds__JointState_ sample{};
};

void BM_RawDdsRobotStateRoundTrip(benchmark::State& state) {
  RawPingPong pp(false);
  if (!pp.ok() || !pp.roundTrip(-1, 0.05)) {
    state.SkipWithError("no echo from domo_ports_peer raw-echo");
    return;
  }
  std::vector<double> rtt;
  rtt.reserve(static_cast<std::size_t>(state.max_iterations));
  double seq = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    if (!pp.roundTrip(++seq, 0.1)) {
      state.SkipWithError("echo lost");
      break;
    }
    rtt.push_back(us(Clock::now() - t0));
  }
  report(state, rtt);
}

void BM_RawDdsRobotStateThroughput(benchmark::State& state) {
  RawPingPong pp(true);
  if (!pp.ok() || !pp.roundTrip(-1, 0.05)) {
    state.SkipWithError("no echo from domo_ports_peer raw-echo");
    return;
  }
  double sent = 0, received = 0, got = 0;
  for (auto _ : state) {
    while (sent - received < kWindow) pp.send(++sent);
    while (!pp.take(&got)) std::this_thread::yield();
    ++received;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// --- libdomo's conversion alone ------------------------------------------------------------------

void BM_JointStateCodec(benchmark::State& state) {
  const slate::PortType type = slate::PortCodec<ports::JointState>::type();
  auto codec = ports::dds::makeJointStateCodec(type);
  const auto m = std::make_unique<ports::JointState>(ports::test::sampleJointState(0));
  std::vector<std::byte> in(sizeof(ports::JointState)), out(sizeof(ports::JointState));
  slate::PortCodec<ports::JointState>::encode(*m, in.data());
  std::int64_t stamp = 0;
  for (auto _ : state) {
    const void* sample = codec->encode(in.data(), 123);
    benchmark::DoNotOptimize(codec->decode(sample, 0, out.data(), &stamp));
    benchmark::ClobberMemory();
  }
}

}  // namespace

BENCHMARK(BM_JointStateCodec);
BENCHMARK(BM_LocalRobotStateRoundTrip)->Iterations(20000)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DdsRobotStateRoundTrip)->Iterations(5000)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RawDdsRobotStateRoundTrip)->Iterations(5000)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DdsRobotStateThroughput)->Iterations(20000)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RawDdsRobotStateThroughput)->Iterations(20000)->UseRealTime()->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
