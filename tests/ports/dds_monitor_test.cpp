// domo_ports_monitor (tools/ports_monitor.cpp) finds the topics of another process, reads them and
// shows what arrives, without publishing anything.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "domo/ports/dds_transport.hpp"
#include "domo/ports/messages.hpp"
#include "peer_process.hpp"
#include "test_topics.hpp"

namespace domo::ports {
namespace {

/// The last report of the monitor's output (from its last "t=" line on).
std::string lastReport(const std::string& out) {
  const auto p = out.rfind("t=");
  return p == std::string::npos ? std::string() : out.substr(p);
}

TEST(DdsMonitor, ShowsEveryTopicOfAnotherProcessWithoutPublishing) {
  DdsTransportParams params;
  params.domain_id = 78;
  DdsTransport t(params);
  slate::InPort<JointState> in(t, test::T("peer/joint_state"), 1);
  test::PeerProcess peer({"all", "78", test::T("peer"), "5", "20"});
  JointState m;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!in.receive(m) && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(in.link().publishers, 1);

  FILE* p = popen("DOMO_DDS_DOMAIN=78 " DOMO_PORTS_MONITOR " --seconds 1.5 --period 0.5", "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  std::array<char, 4096> buf;
  int publishers_during = 1;
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) {
    out += buf.data();
    publishers_during = std::max(publishers_during, in.link().publishers);
  }
  ASSERT_EQ(pclose(p), 0) << out;
  const std::string report = lastReport(out);
  std::printf("%s", report.c_str());
  EXPECT_NE(report.find("domain 78  "), std::string::npos) << out;  // other runs may add topics
  const char* expected[][2] = {{"joint_state", "sensor_msgs/msg/JointState"},
                               {"joint_commands", "domo_msgs/msg/JointCommand"},
                               {"ses_targets", "domo_msgs/msg/SesTargets"},
                               {"camera_frame", "domo_msgs/msg/CameraFrame"},
                               {"image", "sensor_msgs/msg/Image"},
                               {"skill_status", "domo_msgs/msg/SkillStatus"},
                               {"trace", "std_msgs/msg/String"},
                               {"speech_command", "domo_msgs/msg/SpeechCommand"}};
  for (const auto& [name, type] : expected) {
    const std::string topic = "/" + test::T(std::string("peer/") + name);
    const auto line_start = report.find("  " + topic + " ");
    ASSERT_NE(line_start, std::string::npos) << topic << "\n" << out;
    const std::string line = report.substr(line_start, report.find('\n', line_start) - line_start);
    EXPECT_NE(line.find(type), std::string::npos) << line;
    EXPECT_NE(line.find("pubs 1  alive"), std::string::npos) << line;
  }
  // The values of the peer's seed-5 messages.
  EXPECT_NE(report.find("29 joints, right_shoulder_pitch 5.000 rad"), std::string::npos) << report;
  EXPECT_NE(report.find("AssistedGrasp: Detect (running)"), std::string::npos) << report;
  EXPECT_NE(report.find("320x240 bgr8"), std::string::npos) << report;
  EXPECT_EQ(publishers_during, 1);  // the monitor never published on the topic
}

}  // namespace
}  // namespace domo::ports
