// What DdsTransport's readers discard: samples written with the bare Cyclone DDS C API (as a
// foreign or faulty node would write them) that are malformed, oversized, of another type or stale
// reach the module as "no reading" and are counted; the process does not crash.
#include <dds/dds.h>
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "domo/ports/dds_transport.hpp"
#include "domo/ports/messages.hpp"
#include "domo_msgs.h"
#include "sample_messages.hpp"
#include "test_topics.hpp"
#include "sensor_msgs.h"
#include "std_msgs.h"

namespace domo::ports {
namespace {

using slate::InPort;

template <typename Pred>
bool waitFor(Pred&& pred, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

/// A raw writer in its own participant of the transport's domain (reliable, so nothing is lost).
class RawWriter {
 public:
  RawWriter(std::uint32_t domain, const dds_topic_descriptor_t* desc, const std::string& topic) {
    participant_ = dds_create_participant(domain, nullptr, nullptr);
    const dds_entity_t t = dds_create_topic(participant_, desc, topic.c_str(), nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    writer_ = dds_create_writer(participant_, t, q, nullptr);
    dds_delete_qos(q);
  }
  ~RawWriter() { dds_delete(participant_); }
  bool ok() const { return participant_ > 0 && writer_ > 0; }
  bool matched() const {
    dds_publication_matched_status_t s{};
    dds_get_publication_matched_status(writer_, &s);
    return s.current_count > 0;
  }
  void write(const void* sample) const { ASSERT_EQ(dds_write(writer_, sample), DDS_RETCODE_OK); }
  void writeAt(const void* sample, dds_time_t t) const { ASSERT_EQ(dds_write_ts(writer_, sample, t), DDS_RETCODE_OK); }

 private:
  dds_entity_t participant_ = 0;
  dds_entity_t writer_ = 0;
};

PortQos reliable() {
  PortQos q;
  q.history_depth = 64;
  return q;
}

struct RawJointState {
  std::vector<std::string> names;
  std::vector<char*> name_ptrs;
  std::vector<double> position, velocity, effort;
  sensor_msgs_msg_dds__JointState_ sample{};

  RawJointState(std::size_t n_names, std::size_t n_position) : names(n_names), position(n_position, 0.5) {
    for (std::size_t i = 0; i < n_names; ++i) names[i] = "j" + std::to_string(i);
  }
  const void* get() {
    name_ptrs.clear();
    for (auto& n : names) name_ptrs.push_back(n.data());
    sample.header.stamp = {1, 2};
    sample.header.frame_id = const_cast<char*>("");
    sample.name = {static_cast<uint32_t>(name_ptrs.size()), static_cast<uint32_t>(name_ptrs.size()), name_ptrs.data(),
                   false};
    sample.position = {static_cast<uint32_t>(position.size()), static_cast<uint32_t>(position.size()), position.data(),
                       false};
    sample.velocity = {static_cast<uint32_t>(velocity.size()), static_cast<uint32_t>(velocity.size()), velocity.data(),
                       false};
    sample.effort = {static_cast<uint32_t>(effort.size()), static_cast<uint32_t>(effort.size()), effort.data(), false};
    return &sample;
  }
};

TEST(DdsMalformed, JointStatesThatDoNotFitAreRejectedAndGoodOnesStillArrive) {
  DdsTransport t(DdsTransportParams{61, ""});
  t.setQos(test::T("bad/joint_state"), reliable());
  InPort<JointState> in(t, test::T("bad/joint_state"), 64);
  RawWriter w(61, &sensor_msgs_msg_dds__JointState__desc, "rt/" + test::T("bad/joint_state"));
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE(waitFor([&] { return w.matched(); }, 5.0));

  RawJointState unequal(5, 3);  // 5 names, 3 positions
  w.write(unequal.get());
  RawJointState too_many(kMaxJoints + 8, kMaxJoints + 8);  // 40 joints
  w.write(too_many.get());
  RawJointState long_name(2, 2);
  long_name.names[1] = std::string(kJointNameLength + 10, 'x');  // 42 characters
  w.write(long_name.get());
  RawJointState wrong_velocity(4, 4);
  wrong_velocity.velocity = {1.0};  // neither 4 nor empty
  w.write(wrong_velocity.get());
  RawJointState bad_time(2, 2);
  bad_time.get();
  bad_time.sample.header.stamp.nanosec = 1500000000u;  // nanosec ≥ 1e9
  w.write(&bad_time.sample);
  RawJointState good(3, 3);  // velocity and effort empty: allowed, zeros
  w.write(good.get());

  JointState got;
  ASSERT_TRUE(waitFor([&] { return in.receive(got); }, 5.0));
  EXPECT_EQ(got.count, 3u);
  EXPECT_EQ(got.name[2].view(), "j2");
  EXPECT_EQ(got.position[1], 0.5);
  EXPECT_EQ(got.velocity[1], 0.0);
  EXPECT_EQ(in.lastStampNs(), 1000000002);
  EXPECT_EQ(in.link().rejected, 5u);
  EXPECT_FALSE(in.receive(got));
}

TEST(DdsMalformed, ImagesWhoseSizeDisagreesOrIsTooLargeAreRejected) {
  DdsTransport t(DdsTransportParams{62, ""});
  t.setQos(test::T("bad/image"), reliable());
  InPort<Image> in(t, test::T("bad/image"), 8);
  RawWriter w(62, &sensor_msgs_msg_dds__Image__desc, "rt/" + test::T("bad/image"));
  ASSERT_TRUE(waitFor([&] { return w.matched(); }, 5.0));

  std::vector<std::uint8_t> big(640 * 480 * 3, 9);  // a VGA frame: 4x kMaxImageBytes
  sensor_msgs_msg_dds__Image_ s{};
  s.header.frame_id = const_cast<char*>("eye");
  s.encoding = const_cast<char*>("bgr8");
  s.width = 640;
  s.height = 480;
  s.step = 640 * 3;
  s.data = {static_cast<uint32_t>(big.size()), static_cast<uint32_t>(big.size()), big.data(), false};
  w.write(&s);  // oversized
  s.width = 4;
  s.height = 2;
  s.step = 12;
  s.data._length = 23;  // step * height is 24
  w.write(&s);
  s.data._length = 24;
  w.write(&s);  // good

  auto got = std::make_unique<Image>();
  ASSERT_TRUE(waitFor([&] { return in.receive(*got); }, 5.0));
  EXPECT_EQ(got->width, 4u);
  EXPECT_EQ(got->data[23], 9);
  EXPECT_EQ(in.link().rejected, 2u);
}

TEST(DdsMalformed, CommandsWithAnUnknownModeOrMissingFieldsAreRejected) {
  DdsTransport t(DdsTransportParams{63, ""});
  t.setQos(test::T("bad/cmd"), reliable());
  InPort<JointCommands> in(t, test::T("bad/cmd"), 8);
  RawWriter w(63, &domo_msgs_msg_dds__JointCommand__desc, "rt/" + test::T("bad/cmd"));
  ASSERT_TRUE(waitFor([&] { return w.matched(); }, 5.0));
  char name[] = "right_elbow_pitch";
  char* names[] = {name};
  double angle[] = {0.3}, kps[] = {0.5}, bias[] = {0.0};
  std::uint8_t mode[] = {7};
  domo_msgs_msg_dds__JointCommand_ s{};
  s.header.frame_id = const_cast<char*>("");
  s.name = {1, 1, names, false};
  s.angle = {1, 1, angle, false};
  s.stiffness = {1, 1, kps, false};
  s.bias_torque = {1, 1, bias, false};
  s.mode = {1, 1, mode, false};
  w.write(&s);  // mode 7
  mode[0] = 0;
  s.stiffness._length = 0;  // a command without its stiffness is not applied
  w.write(&s);
  s.stiffness._length = 1;
  w.write(&s);  // good
  JointCommands got;
  ASSERT_TRUE(waitFor([&] { return in.receive(got); }, 5.0));
  EXPECT_EQ(got.count, 1u);
  EXPECT_EQ(got.stiffness[0], 0.5);
  EXPECT_EQ(in.link().rejected, 2u);
}

TEST(DdsMalformed, BlobsOfAnotherTypeOrSizeAreRejected) {
  struct Pair {
    double a = 0, b = 0;
  };
  DdsTransport t(DdsTransportParams{64, ""});
  InPort<Pair> in(t, test::T("bad/blob"), 8);
  const std::string my_type = slate::PortCodec<Pair>::type().name;
  RawWriter w(64, &domo_msgs_msg_dds__Blob__desc, "rt/" + test::T("bad/blob"));
  ASSERT_TRUE(waitFor([&] { return w.matched(); }, 5.0));
  Pair p{1.5, -2.5};
  domo_msgs_msg_dds__Blob_ s{};
  s.header.frame_id = const_cast<char*>("");
  std::string other = "SomeOtherType";
  s.type_name = other.data();
  s.data = {16, 16, reinterpret_cast<std::uint8_t*>(&p), false};
  w.write(&s);  // another type name
  s.type_name = const_cast<char*>(my_type.c_str());
  s.data._length = 15;
  w.write(&s);  // another size
  s.data._length = 16;
  w.write(&s);  // good
  Pair got;
  ASSERT_TRUE(waitFor([&] { return in.receive(got); }, 5.0));
  EXPECT_EQ(got.b, -2.5);
  EXPECT_EQ(in.link().rejected, 2u);
}

TEST(DdsMalformed, AnotherDdsTypeOnTheTopicNeverMatches) {
  // A std_msgs/String writer on a JointState topic: DDS does not match them (the type names
  // differ), so nothing arrives and the reader counts no publisher.
  DdsTransport t(DdsTransportParams{65, ""});
  InPort<JointState> in(t, test::T("bad/typed"), 8);
  RawWriter w(65, &std_msgs_msg_dds__String__desc, "rt/" + test::T("bad/typed"));
  ASSERT_TRUE(w.ok());
  std_msgs_msg_dds__String_ s{const_cast<char*>("hello")};
  JointState got;
  for (int i = 0; i < 50; ++i) {
    w.write(&s);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_FALSE(in.receive(got));
  EXPECT_FALSE(w.matched());
  EXPECT_EQ(in.link().publishers, 0);
  EXPECT_FALSE(in.link().alive);
}

TEST(DdsMalformed, StaleMessagesAreNoReading) {
  // JointState's default maximum age is 50 ms: a message written 200 ms ago is discarded.
  DdsTransport t(DdsTransportParams{66, ""});
  PortQos q = DdsTransport::defaultQos(slate::PortCodec<JointState>::type());
  q.reliability = Reliability::reliable;  // the raw writer is reliable and offers no deadline:
  q.deadline_ns = 0;                      // a requested one would not match it
  t.setQos(test::T("bad/stale"), q);
  InPort<JointState> in(t, test::T("bad/stale"), 8);
  RawWriter w(66, &sensor_msgs_msg_dds__JointState__desc, "rt/" + test::T("bad/stale"));
  ASSERT_TRUE(waitFor([&] { return w.matched(); }, 5.0));
  RawJointState m(2, 2);
  w.writeAt(m.get(), dds_time() - DDS_MSECS(200));
  JointState got;
  ASSERT_TRUE(waitFor([&] { return in.receive(got) || in.link().stale > 0; }, 5.0));
  EXPECT_EQ(in.link().stale, 1u);
  EXPECT_FALSE(in.receive(got));
  w.writeAt(m.get(), dds_time() - DDS_MSECS(10));  // 10 ms old: a reading
  ASSERT_TRUE(waitFor([&] { return in.receive(got); }, 5.0));
  EXPECT_EQ(got.count, 2u);
  EXPECT_EQ(in.link().stale, 1u);
}

}  // namespace
}  // namespace domo::ports
