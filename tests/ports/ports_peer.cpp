// domo_ports_peer: the other process of the ports tests and benchmarks.
//
//   domo_ports_peer all   <domain> <prefix> <seed> <seconds>        every message type at 50 Hz
//   domo_ports_peer state <domain> <topic> <rate_hz> <seconds> <seed>  JointState at rate_hz
//   domo_ports_peer blob  <domain> <topic> <seconds>                 a 16-byte Mistyped message at 50 Hz
//   domo_ports_peer echo  <domain> <in> <out> <reliable> <depth>     JointState echo through DdsTransport
//   domo_ports_peer raw-echo <domain> <in> <out> <reliable> <depth>  the same with the bare Cyclone DDS C API
//
// Stamps: seed * 1e9 + k * 1e6 ns for the k-th message. Exits after <seconds> or when killed.
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "domo/ports/dds_transport.hpp"
#include "domo/ports/messages.hpp"
#include "sample_messages.hpp"
#include "sensor_msgs.h"

namespace {

using namespace domo;
using Clock = std::chrono::steady_clock;

struct Mistyped {  // the same size as a 16-byte message of another type
  double a = 1.0, b = 2.0;
};

int usage() {
  std::fprintf(stderr, "usage: domo_ports_peer all|state|blob|echo|raw-echo ... (see ports_peer.cpp)\n");
  return 2;
}

template <typename F>
void every(double rate_hz, double seconds, F&& f) {
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  auto next = Clock::now();
  for (std::int64_t k = 0; Clock::now() < end; ++k) {
    f(k);
    next += period;
    std::this_thread::sleep_until(next);
  }
}

ports::DdsTransport transport(const char* domain) {
  ports::DdsTransportParams p;
  p.domain_id = static_cast<std::uint32_t>(std::atoi(domain));
  return ports::DdsTransport(p);
}

int all(const char* domain, const std::string& prefix, int seed, double seconds) {
  ports::DdsTransportParams p;
  p.domain_id = static_cast<std::uint32_t>(std::atoi(domain));
  ports::DdsTransport t(p);
  slate::OutPort<ports::JointState> js(t, prefix + "/joint_state");
  slate::OutPort<ports::JointCommands> jc(t, prefix + "/joint_commands");
  slate::OutPort<ports::SesTargets> ses(t, prefix + "/ses_targets");
  slate::OutPort<ports::CameraFrameInfo> cam(t, prefix + "/camera_frame");
  slate::OutPort<ports::Image> img(t, prefix + "/image");
  slate::OutPort<ports::SkillStatus> skill(t, prefix + "/skill_status");
  slate::OutPort<ports::TraceLine> trace(t, prefix + "/trace");
  slate::OutPort<ports::SpeechCommand> speech(t, prefix + "/speech_command");
  const auto js_m = ports::test::sampleJointState(seed);
  const auto jc_m = ports::test::sampleJointCommands(seed);
  const auto ses_m = ports::test::sampleSesTargets(seed);
  const auto cam_m = ports::test::sampleCameraFrame(seed);
  const auto img_m = std::make_unique<ports::Image>(ports::test::sampleImage(seed));
  const auto skill_m = ports::test::sampleSkillStatus(seed);
  const auto trace_m = ports::test::sampleTraceLine(seed);
  const auto speech_m = ports::test::sampleSpeechCommand(seed);
  every(50.0, seconds, [&](std::int64_t k) {
    const std::int64_t stamp = seed * 1000000000LL + k * 1000000LL;
    js.send(js_m, stamp);
    jc.send(jc_m, stamp);
    ses.send(ses_m, stamp);
    cam.send(cam_m, stamp);
    img.send(*img_m, stamp);
    skill.send(skill_m, stamp);
    trace.send(trace_m, stamp);
    speech.send(speech_m, stamp);
  });
  return 0;
}

int state(const char* domain, const std::string& topic, double rate, double seconds, int seed) {
  auto t = transport(domain);
  slate::OutPort<ports::JointState> out(t, topic);
  const auto m = ports::test::sampleJointState(seed);
  every(rate, seconds, [&](std::int64_t k) { out.send(m, seed * 1000000000LL + k * 1000000LL); });
  return 0;
}

int blob(const char* domain, const std::string& topic, double seconds) {
  auto t = transport(domain);
  slate::OutPort<Mistyped> out(t, topic);
  every(50.0, seconds, [&](std::int64_t k) { out.send(Mistyped{}, k); });
  return 0;
}

ports::PortQos echoQos(bool reliable, int depth) {
  ports::PortQos q;
  q.reliability = reliable ? ports::Reliability::reliable : ports::Reliability::best_effort;
  q.history_depth = static_cast<std::uint32_t>(depth);
  return q;
}

int echo(const char* domain, const std::string& in_topic, const std::string& out_topic, bool reliable, int depth) {
  auto t = transport(domain);
  t.setQos(in_topic, echoQos(reliable, depth));
  t.setQos(out_topic, echoQos(reliable, depth));
  slate::InPort<ports::JointState> in(t, in_topic, static_cast<std::size_t>(depth));
  slate::OutPort<ports::JointState> out(t, out_topic);
  auto m = std::make_unique<ports::JointState>();
  for (;;) {
    if (in.receive(*m)) {
      out.send(*m, in.lastStampNs());
    } else {
      std::this_thread::yield();
    }
  }
}

// The same echo without libdomo's layer: loaned samples written straight back.
int rawEcho(const char* domain, const std::string& in_topic, const std::string& out_topic, bool reliable, int depth) {
  const auto id = static_cast<dds_domainid_t>(std::atoi(domain));
  if (dds_create_domain(id, ports::loopbackConfig().c_str()) < 0) return 3;
  const dds_entity_t p = dds_create_participant(id, nullptr, nullptr);
  const dds_entity_t ti =
      dds_create_topic(p, &sensor_msgs_msg_dds__JointState__desc, in_topic.c_str(), nullptr, nullptr);
  const dds_entity_t to =
      dds_create_topic(p, &sensor_msgs_msg_dds__JointState__desc, out_topic.c_str(), nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  const dds_entity_t r = dds_create_reader(p, ti, q, nullptr);
  const dds_entity_t w = dds_create_writer(p, to, q, nullptr);
  dds_delete_qos(q);
  if (p < 0 || ti < 0 || to < 0 || r < 0 || w < 0) return 3;
  for (;;) {
    void* buf[1] = {nullptr};
    dds_sample_info_t info;
    const dds_return_t n = dds_take(r, buf, &info, 1, 1);
    if (n > 0) {
      if (info.valid_data) dds_write(w, buf[0]);
      dds_return_loan(r, buf, n);
    } else {
      std::this_thread::yield();
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string mode = argv[1];
  try {
    if (mode == "all" && argc == 6) return all(argv[2], argv[3], std::atoi(argv[4]), std::atof(argv[5]));
    if (mode == "state" && argc == 7) {
      return state(argv[2], argv[3], std::atof(argv[4]), std::atof(argv[5]), std::atoi(argv[6]));
    }
    if (mode == "blob" && argc == 5) return blob(argv[2], argv[3], std::atof(argv[4]));
    if (mode == "echo" && argc == 7)
      return echo(argv[2], argv[3], argv[4], std::atoi(argv[5]) != 0, std::atoi(argv[6]));
    if (mode == "raw-echo" && argc == 7) {
      return rawEcho(argv[2], argv[3], argv[4], std::atoi(argv[5]) != 0, std::atoi(argv[6]));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "domo_ports_peer: %s\n", e.what());
    return 1;
  }
  return usage();
}
