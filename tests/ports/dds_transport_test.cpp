// DdsTransport within one process: ROS 2 topic and type names, every message type through DDS, the
// stamps, QoS checks, type mismatches, and the same Slate module code on LocalTransport and on DDS.
#include "domo/ports/dds_transport.hpp"

#include <dds/dds.h>
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "allocation_counter.hpp"
#include "domo/core/clock.hpp"
#include "domo/ports/messages.hpp"
#include "domo/slate/common.hpp"
#include "domo/slate/local_transport.hpp"
#include "domo/slate/module.hpp"
#include "domo/slate/process.hpp"
#include "message_compare.hpp"
#include "sample_messages.hpp"
#include "test_topics.hpp"

namespace domo::ports {
namespace {

using slate::DeclarationError;
using slate::InPort;
using slate::OutPort;
using slate::PortCodec;

DdsTransportParams domain(std::uint32_t id) {
  DdsTransportParams p;
  p.domain_id = id;
  return p;
}

template <typename Pred>
bool waitFor(Pred&& pred, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

struct Other16 {
  std::int64_t x = 0, y = 0;
};
::testing::AssertionResult same(const Other16& a, const Other16& b) {
  return a.x == b.x && a.y == b.y ? ::testing::AssertionSuccess() : ::testing::AssertionFailure();
}

/// Send `msg` until the reader has one; the message and its stamp arrive unchanged.
template <typename T>
void roundTrip(DdsTransport& a, DdsTransport& b, const std::string& topic, const T& msg, std::int64_t stamp) {
  OutPort<T> out(a, topic);
  InPort<T> in(b, topic, 4);
  auto got = std::make_unique<T>();
  ASSERT_TRUE(waitFor(
      [&] {
        out.send(msg, stamp);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        return in.receive(*got);
      },
      5.0))
      << topic;
  using test::same;
  EXPECT_TRUE(same(msg, *got)) << topic;
  EXPECT_EQ(in.lastStampNs(), stamp) << topic;
  EXPECT_EQ(in.link().rejected, 0u);
  EXPECT_EQ(in.link().stale, 0u);
}

TEST(DdsTransport, TopicNamesFollowTheRos2Convention) {
  EXPECT_EQ(DdsTransport::ddsTopicName("robot/joint_states"), "rt/robot/joint_states");
  EXPECT_EQ(DdsTransport::ddsTopicName("/vision/faces"), "rt/vision/faces");
  for (const char* bad : {"", "/", "Wire:Motors", "a//b", "a/", "1abc", "has space"}) {
    EXPECT_THROW(DdsTransport::ddsTopicName(bad), DeclarationError) << bad;
  }
}

TEST(DdsTransport, TypeNamesAreRos2OnesWhereAStandardMessageFits) {
  EXPECT_EQ(DdsTransport::ddsTypeName(PortCodec<JointState>::type()), "sensor_msgs::msg::dds_::JointState_");
  EXPECT_EQ(DdsTransport::ddsTypeName(PortCodec<Image>::type()), "sensor_msgs::msg::dds_::Image_");
  EXPECT_EQ(DdsTransport::ddsTypeName(PortCodec<TraceLine>::type()), "std_msgs::msg::dds_::String_");
  EXPECT_EQ(DdsTransport::ddsTypeName(PortCodec<JointCommands>::type()), "domo_msgs::msg::dds_::JointCommand_");
  EXPECT_EQ(DdsTransport::ddsTypeName(PortCodec<SesTargets>::type()), "domo_msgs::msg::dds_::SesTargets_");
  EXPECT_EQ(DdsTransport::ddsTypeName(PortCodec<CameraFrameInfo>::type()), "domo_msgs::msg::dds_::CameraFrame_");
  EXPECT_EQ(DdsTransport::ddsTypeName(PortCodec<SkillStatus>::type()), "domo_msgs::msg::dds_::SkillStatus_");
  EXPECT_EQ(DdsTransport::ddsTypeName(PortCodec<SpeechCommand>::type()), "domo_msgs::msg::dds_::SpeechCommand_");
  EXPECT_EQ(DdsTransport::ddsTypeName(PortCodec<Other16>::type()), "domo_msgs::msg::dds_::Blob_");
}

TEST(DdsTransport, EveryMessageTypeArrivesUnchangedWithItsStamp) {
  DdsTransport a(domain(51)), b(domain(51));  // two participants of one domain in this process
  roundTrip(a, b, test::T("t/joint_state"), test::sampleJointState(3), 1700000000123456789LL);
  roundTrip(a, b, test::T("t/joint_commands"), test::sampleJointCommands(3), 42);
  roundTrip(a, b, test::T("t/ses_targets"), test::sampleSesTargets(3), 0);
  roundTrip(a, b, test::T("t/camera_frame"), test::sampleCameraFrame(3), 5000000000LL);
  roundTrip(a, b, test::T("t/image"), *std::make_unique<Image>(test::sampleImage(3)), 7);
  roundTrip(a, b, test::T("t/skill_status"), test::sampleSkillStatus(3), 8);
  roundTrip(a, b, test::T("t/speech_command"), test::sampleSpeechCommand(3), 9);
  roundTrip(a, b, test::T("t/other"), Other16{-5, 77}, 10);
}

TEST(DdsTransport, NegativeStampsRoundTripThroughTheHeaderTime) {
  // builtin_interfaces/Time keeps sec and nanosec ∈ [0, 1e9): -1.5 s is {-2, 5e8}.
  DdsTransport a(domain(52)), b(domain(52));
  roundTrip(a, b, test::T("t/neg"), test::sampleJointState(0), -1500000000LL);
}

TEST(DdsTransport, TheTraceTravelsAsAStdMsgsStringStampedWithTheWriteTime) {
  DdsTransport a(domain(53)), b(domain(53));
  OutPort<TraceLine> out(a, test::T("t/trace"));
  InPort<TraceLine> in(b, test::T("t/trace"), 4);
  const TraceLine line = test::sampleTraceLine(1);
  TraceLine got;
  const std::int64_t before = dds_time();
  ASSERT_TRUE(waitFor(
      [&] {
        out.send(line, 0);
        return in.receive(got);
      },
      5.0));
  EXPECT_TRUE(test::same(line, got));
  EXPECT_GE(in.lastStampNs(), before);  // std_msgs/String has no header: the DDS source timestamp
}

TEST(DdsTransport, QosIsCheckedAndDefaultsFollowTheMessageType) {
  DdsTransport t(domain(54));
  PortQos bad;
  bad.history_depth = 0;
  EXPECT_THROW(t.setQos("x", bad), DeclarationError);
  bad = PortQos{};
  bad.deadline_ns = -1;
  EXPECT_THROW(t.setQos("x", bad), DeclarationError);
  EXPECT_THROW(t.setQos("bad name", PortQos{}), DeclarationError);

  const PortQos js = DdsTransport::defaultQos(PortCodec<JointState>::type());
  EXPECT_EQ(js.reliability, Reliability::best_effort);
  EXPECT_EQ(js.history_depth, 1u);
  EXPECT_EQ(js.deadline_ns, 50000000);
  EXPECT_EQ(js.max_age_ns, 50000000);
  const PortQos cmd = DdsTransport::defaultQos(PortCodec<JointCommands>::type());
  EXPECT_EQ(cmd.reliability, Reliability::reliable);
  EXPECT_TRUE(DdsTransport::defaultQos(PortCodec<SkillStatus>::type()).transient_local);

  PortQos mine;
  mine.history_depth = 3;
  t.setQos("mine", mine);
  EXPECT_EQ(t.qos("mine", PortCodec<JointState>::type()).history_depth, 3u);
  EXPECT_EQ(t.qos("/mine", PortCodec<JointState>::type()).history_depth, 3u);
  EXPECT_EQ(t.qos("other", PortCodec<JointState>::type()).history_depth, 1u);
}

TEST(DdsTransport, OneTypeAndOnePublisherPerTopicInATransport) {
  DdsTransport t(domain(55));
  OutPort<JointState> out(t, test::T("robot/state"));
  EXPECT_THROW((OutPort<JointState>(t, test::T("robot/state"))), DeclarationError);
  EXPECT_THROW((OutPort<JointState>(t, "/" + test::T("robot/state"))), DeclarationError);  // the same DDS topic
  try {
    InPort<SkillStatus> wrong(t, test::T("robot/state"));
    FAIL() << "no exception";
  } catch (const DeclarationError& e) {
    EXPECT_NE(std::string(e.what()).find("domo_ports/JointState"), std::string::npos) << e.what();
  }
  EXPECT_THROW((InPort<JointState>(t, test::T("robot/state"), 0)), DeclarationError);
  EXPECT_EQ(t.topics(), std::vector<std::string>{test::T("robot/state")});
}

TEST(DdsTransport, AMessageThatCannotBeEncodedIsNotSent) {
  DdsTransport a(domain(56)), b(domain(56));
  PortQos q;  // reliable, so a sent message is not lost
  a.setQos(test::T("t/big"), q);
  b.setQos(test::T("t/big"), q);
  OutPort<JointState> out(a, test::T("t/big"));
  InPort<JointState> in(b, test::T("t/big"), 4);
  ASSERT_TRUE(waitFor([&] { return in.link().publishers == 1; }, 5.0));
  JointState m = test::sampleJointState(0);
  m.count = kMaxJoints + 1;
  EXPECT_FALSE(out.send(m, 1));
  EXPECT_EQ(out.drops(), 1u);
  m.count = 2;
  EXPECT_TRUE(out.send(m, 2));
  JointState got;
  ASSERT_TRUE(waitFor([&] { return in.receive(got); }, 5.0));
  EXPECT_EQ(in.lastStampNs(), 2);  // only the good one arrived
  EXPECT_EQ(got.count, 2u);
  EXPECT_FALSE(in.receive(got));
}

TEST(DdsTransport, AnotherPortTypeOnABlobTopicIsRejected) {
  // Two transports (as two programs would) disagree on a topic's C++ type of the same size: both
  // travel as domo_msgs/Blob, and the type name in the blob tells the reader to drop them.
  struct Mistyped {
    double a = 1.0, b = 2.0;
  };
  static_assert(sizeof(Mistyped) == sizeof(Other16));
  DdsTransport a(domain(57)), b(domain(57));
  OutPort<Mistyped> out(a, test::T("t/blob"));
  InPort<Other16> in(b, test::T("t/blob"), 4);
  Other16 got;
  ASSERT_TRUE(waitFor(
      [&] {
        out.send(Mistyped{}, 1);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        EXPECT_FALSE(in.receive(got));  // reading discards and counts them
        return in.link().rejected >= 3;
      },
      5.0));
  EXPECT_FALSE(in.receive(got));
}

TEST(DdsTransport, SendReceiveAndLinkMakeNoAllocationInLibdomo) {
  // The counter sees operator new, i.e. libdomo's (and the standard library's) allocations;
  // Cyclone DDS allocates with malloc inside dds_write and dds_take, which it does not count.
  DdsTransport a(domain(59)), b(domain(59));
  OutPort<JointState> out(a, test::T("t/alloc"));
  InPort<JointState> in(b, test::T("t/alloc"), 4);
  OutPort<Other16> blob_out(a, test::T("t/alloc_blob"));
  InPort<Other16> blob_in(b, test::T("t/alloc_blob"), 4);
  const JointState m = test::sampleJointState(1);
  JointState got;
  Other16 o;
  ASSERT_TRUE(waitFor(
      [&] {
        out.send(m, 1);
        blob_out.send(Other16{1, 2}, 1);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        return in.receive(got) && blob_in.receive(o);
      },
      5.0));
  std::size_t received = 0;
  domo::test::AllocationCounter count;
  for (int i = 0; i < 200; ++i) {
    out.send(m, i);
    blob_out.send(Other16{i, i}, i);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    while (in.receive(got)) ++received;
    while (blob_in.receive(o)) ++received;
    (void)in.link();
    (void)in.available();
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_GT(received, 100u);
}

// --- the same module code on either transport ------------------------------------------------------

class Sender : public slate::Module {
 public:
  Sender(slate::Process& p, slate::Transport& t) : Module(p, "Sender"), out_(t, test::T("sys/joint_state")) {
    addThread("send", 10, [this] {
      JointState m = test::sampleJointState(0);
      m.position[0] = static_cast<double>(n_++);
      out_.send(m, process().nowNs());
    });
  }

 private:
  OutPort<JointState> out_;
  int n_ = 0;
};

class Receiver : public slate::Module {
 public:
  Receiver(slate::Process& p, slate::Transport& t) : Module(p, "Receiver"), in_(t, test::T("sys/joint_state"), 8) {
    addThread("read", 10, [this] {
      while (in_.receive(m_)) {
        if (m_.position[0] <= last) in_order = false;
        last = m_.position[0];
      }
    });
  }
  double last = -1.0;
  bool in_order = true;

 private:
  InPort<JointState> in_;
  JointState m_;
};

class SameCode : public ::testing::TestWithParam<bool> {};

TEST_P(SameCode, ASlateModuleRunsUnchangedOnLocalAndDds) {
  std::unique_ptr<slate::Transport> t;
  if (GetParam()) {
    t = std::make_unique<DdsTransport>(domain(58));
  } else {
    t = std::make_unique<slate::LocalTransport>();
  }
  WallClock clock;
  slate::Process robot(clock, slate::ProcessParams{"robot"});
  slate::Process task(clock, slate::ProcessParams{"task"});
  robot.add<Sender>(*t);
  auto& rx = task.add<Receiver>(*t);
  for (int i = 0; i < 300 && rx.last < 20.0; ++i) {
    robot.runCycle();
    task.runCycle();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_GE(rx.last, 20.0);  // the 21st message arrived
  EXPECT_TRUE(rx.in_order);
}

INSTANTIATE_TEST_SUITE_P(Transport, SameCode, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "dds" : "local"; });

}  // namespace
}  // namespace domo::ports
