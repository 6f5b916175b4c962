// DdsTransport between processes: the peer program (ports_peer.cpp) publishes, this process
// subscribes. Every message type crosses; a killed publisher is noticed within its deadline and the
// reader then has no reading; a restarted one is picked up; another domain id is not heard.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>

#include "domo/ports/dds_transport.hpp"
#include "domo/ports/messages.hpp"
#include "message_compare.hpp"
#include "peer_process.hpp"
#include "test_topics.hpp"
#include "sample_messages.hpp"

namespace domo::ports {
namespace {

using slate::InPort;
using Clock = std::chrono::steady_clock;
using test::PeerProcess;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

template <typename Pred>
bool waitFor(Pred&& pred, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return pred();
}

DdsTransportParams domain(std::uint32_t id) {
  DdsTransportParams p;
  p.domain_id = id;
  return p;
}

/// Receive on `in` until a message arrives (5 s at most); compare it with `expected`; its stamp is
/// one the peer made for `seed` (seed * 1e9 + k * 1e6).
template <typename T>
void expectArrives(InPort<T>& in, const T& expected, int seed) {
  auto got = std::make_unique<T>();
  ASSERT_TRUE(waitFor([&] { return in.receive(*got); }, 5.0)) << in.topic();
  EXPECT_TRUE(test::same(expected, *got)) << in.topic();
  const std::int64_t k = (in.lastStampNs() - seed * 1000000000LL) / 1000000LL;
  EXPECT_EQ(in.lastStampNs(), seed * 1000000000LL + k * 1000000LL) << in.topic();
  EXPECT_GE(k, 0);
  EXPECT_EQ(in.link().rejected, 0u);
}

TEST(DdsProcesses, EveryMessageTypeCrossesFromAnotherProcess) {
  DdsTransport t(domain(71));
  InPort<JointState> js(t, test::T("peer/joint_state"), 4);
  InPort<JointCommands> jc(t, test::T("peer/joint_commands"), 4);
  InPort<SesTargets> ses(t, test::T("peer/ses_targets"), 4);
  InPort<CameraFrameInfo> cam(t, test::T("peer/camera_frame"), 4);
  InPort<Image> img(t, test::T("peer/image"), 2);
  InPort<SkillStatus> skill(t, test::T("peer/skill_status"), 4);
  InPort<TraceLine> trace(t, test::T("peer/trace"), 4);
  InPort<SpeechCommand> speech(t, test::T("peer/speech_command"), 4);
  PeerProcess peer({"all", "71", test::T("peer"), "5", "20"});
  expectArrives(js, test::sampleJointState(5), 5);
  expectArrives(jc, test::sampleJointCommands(5), 5);
  expectArrives(ses, test::sampleSesTargets(5), 5);
  expectArrives(cam, test::sampleCameraFrame(5), 5);
  expectArrives(img, *std::make_unique<Image>(test::sampleImage(5)), 5);
  expectArrives(skill, test::sampleSkillStatus(5), 5);
  auto line = std::make_unique<TraceLine>();
  ASSERT_TRUE(waitFor([&] { return trace.receive(*line); }, 5.0));  // stamped with the write time
  EXPECT_TRUE(test::same(test::sampleTraceLine(5), *line));
  expectArrives(speech, test::sampleSpeechCommand(5), 5);
}

/// Wait for the link to come alive with messages flowing; returns false on timeout.
bool waitAlive(InPort<JointState>& in, JointState& m, double seconds) {
  return waitFor([&] { return in.latest(m) && in.link().alive; }, seconds);
}

/// Kill the publisher right after a message was read and measure how long after its last message
/// (that one, or one still read after the kill) the reader says it is gone.
double killAndTimeLoss(PeerProcess& peer, InPort<JointState>& in) {
  JointState m;
  while (in.latest(m)) {
  }
  while (!in.receive(m)) std::this_thread::yield();  // a message has just arrived
  Clock::time_point last = Clock::now();
  peer.signalKill();
  while (in.link().alive) {
    if (in.latest(m)) last = Clock::now();
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    if (since(last) > 5.0) break;
  }
  const double lost_after = since(last);
  peer.kill();  // reap
  return lost_after;
}

TEST(DdsProcesses, AKilledPublisherIsNoticedWithinItsDeadlineAndThereIsNoReading) {
  DdsTransport t(domain(72));
  InPort<JointState> in(t, test::T("robot/joint_state"), 1);
  const double deadline =
      1e-9 * static_cast<double>(DdsTransport::defaultQos(slate::PortCodec<JointState>::type()).deadline_ns);
  ASSERT_DOUBLE_EQ(deadline, 0.050);
  PeerProcess peer({"state", "72", test::T("robot/joint_state"), "200", "30", "1"});
  JointState m;
  ASSERT_TRUE(waitAlive(in, m, 5.0));
  EXPECT_TRUE(test::same(test::sampleJointState(1), m));
  EXPECT_EQ(in.link().publishers, 1);

  const double lost_after = killAndTimeLoss(peer, in);
  std::printf("publisher lost %.1f ms after its last message (deadline %.0f ms)\n", 1e3 * lost_after, 1e3 * deadline);
  // The deadline timer starts at the last message's arrival, which we read at once; 5 ms below and
  // 20 ms above the deadline for polling and scheduling delays on a loaded machine.
  EXPECT_GE(lost_after, deadline - 0.005);
  EXPECT_LE(lost_after, deadline + 0.020);
  EXPECT_FALSE(in.link().alive);
  EXPECT_GE(in.link().deadline_missed, 1u);
  EXPECT_FALSE(in.latest(m));  // no reading
}

TEST(DdsProcesses, ARestartedPublisherIsPickedUpAgain) {
  DdsTransport t(domain(73));
  InPort<JointState> in(t, test::T("robot/joint_state"), 1);
  JointState m;
  auto first = std::make_unique<PeerProcess>(
      std::vector<std::string>{"state", "73", test::T("robot/joint_state"), "200", "30", "1"});
  ASSERT_TRUE(waitAlive(in, m, 5.0));
  EXPECT_EQ(m.position[0], test::sampleJointState(1).position[0]);
  killAndTimeLoss(*first, in);
  ASSERT_FALSE(in.link().alive);

  const Clock::time_point restart = Clock::now();
  PeerProcess second({"state", "73", test::T("robot/joint_state"), "200", "30", "2"});
  ASSERT_TRUE(waitAlive(in, m, 5.0));
  std::printf("restarted publisher picked up %.0f ms after its start\n", 1e3 * since(restart));
  EXPECT_TRUE(test::same(test::sampleJointState(2), m));  // the new process's messages
  EXPECT_TRUE(in.link().alive);
}

TEST(DdsProcesses, APublisherThatExitsIsGoneAtOnceEvenWithoutADeadline) {
  // A process that ends normally unregisters its writers: the link goes down when DDS tells, not
  // after a deadline or the 2 s lease. Here the port has no deadline.
  DdsTransport t(domain(77));
  PortQos q = DdsTransport::defaultQos(slate::PortCodec<JointState>::type());
  q.deadline_ns = 0;
  t.setQos(test::T("robot/joint_state"), q);
  InPort<JointState> in(t, test::T("robot/joint_state"), 1);
  PeerProcess peer({"state", "77", test::T("robot/joint_state"), "200", "1.0", "1"});  // ends after 1 s
  JointState m;
  ASSERT_TRUE(waitAlive(in, m, 5.0));
  ASSERT_EQ(peer.wait(), 0);
  const Clock::time_point exited = Clock::now();
  ASSERT_TRUE(waitFor([&] { return !in.link().alive; }, 5.0));
  std::printf("publisher that exited gone %.1f ms after its exit\n", 1e3 * since(exited));
  EXPECT_LT(since(exited), 0.5);  // well before the 2 s lease
  EXPECT_EQ(in.link().publishers, 0);
}

TEST(DdsProcesses, WithoutADeadlineAKilledPublisherIsLostWhenItsLeaseExpires) {
  // The shipped configurations give every participant a 2 s lease: a killed process's writers are
  // dropped 2 s after the last sign of life from it, the only notice a port without a deadline gets.
  DdsTransport t(domain(81));
  PortQos q = DdsTransport::defaultQos(slate::PortCodec<JointState>::type());
  q.deadline_ns = 0;
  q.max_age_ns = 0;
  t.setQos(test::T("robot/joint_state"), q);
  InPort<JointState> in(t, test::T("robot/joint_state"), 1);
  PeerProcess peer({"state", "81", test::T("robot/joint_state"), "200", "30", "1"});
  JointState m;
  ASSERT_TRUE(waitAlive(in, m, 5.0));
  const Clock::time_point killed = Clock::now();
  peer.signalKill();
  ASSERT_TRUE(waitFor([&] { return !in.link().alive; }, 6.0));
  const double lost_after = since(killed);
  std::printf("publisher without a deadline lost %.2f s after the kill (lease 2 s)\n", lost_after);
  EXPECT_GE(lost_after, 1.5);
  EXPECT_LE(lost_after, 3.0);
  EXPECT_EQ(in.link().publishers, 0);
}

TEST(DdsProcesses, SystemsOnDifferentDomainIdsDoNotHearEachOther) {
  DdsTransport same(domain(74));   // the peer's system
  DdsTransport other(domain(75));  // another system on the same machine
  InPort<JointState> heard(same, test::T("robot/joint_state"), 1);
  InPort<JointState> unheard(other, test::T("robot/joint_state"), 1);
  PeerProcess peer({"state", "74", test::T("robot/joint_state"), "200", "30", "1"});
  JointState m;
  ASSERT_TRUE(waitAlive(heard, m, 5.0));  // the peer is publishing
  std::uint64_t n = 0;
  for (int i = 0; i < 500; ++i) {  // 0.5 s
    while (heard.receive(m)) ++n;
    EXPECT_FALSE(unheard.receive(m));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_GT(n, 20u);
  EXPECT_EQ(unheard.link().publishers, 0);
  EXPECT_FALSE(unheard.link().alive);
}

TEST(DdsProcesses, AMistypedPublisherInAnotherProcessIsRejectedWithoutHarm) {
  struct Expected {  // 16 bytes, like the peer's Mistyped
    std::int64_t x = 0, y = 0;
  };
  DdsTransport t(domain(76));
  InPort<Expected> in(t, test::T("peer/blob"), 8);
  PeerProcess peer({"blob", "76", test::T("peer/blob"), "30"});
  Expected e;
  ASSERT_TRUE(waitFor([&] { return in.receive(e) || in.link().rejected >= 5; }, 5.0));
  EXPECT_GE(in.link().rejected, 5u);
  EXPECT_FALSE(in.receive(e));
  EXPECT_EQ(in.link().publishers, 1);
}

}  // namespace
}  // namespace domo::ports
