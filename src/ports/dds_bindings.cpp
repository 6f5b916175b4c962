// Which DDS type and default QoS each port type gets (docs/ports.md, "Topics and types", "QoS").
#include <array>

#include "dds_codecs.hpp"

namespace domo::ports::dds {
namespace {

constexpr std::int64_t kMs = 1000000;

// Periodic control data: the newest value is what matters, a lost one is replaced by the next; a
// publisher is lost when nothing came for the deadline, a value older than max_age is no reading.
constexpr PortQos controlState(std::int64_t deadline_ms) {
  return PortQos{Reliability::best_effort, 1, false, deadline_ms * kMs, deadline_ms * kMs, 0};
}

const std::array<Binding, 8>& typed() {
  static const std::array<Binding, 8> table = {{
      // 100 Hz robot state (thesis §5.1): a deadline of 5 periods
      {"domo_ports/JointState", sizeof(JointState), &sensor_msgs_msg_dds__JointState__desc, controlState(50),
       makeJointStateCodec},
      // commands: every one arrives (reliable), the newest counts, none older than 50 ms is applied
      {"domo_ports/JointCommands", sizeof(JointCommands), &domo_msgs_msg_dds__JointCommand__desc,
       PortQos{Reliability::reliable, 1, false, 50 * kMs, 50 * kMs, 0}, makeJointCommandsCodec},
      {"domo_ports/SesTargets", sizeof(SesTargets), &domo_msgs_msg_dds__SesTargets__desc, controlState(200),
       makeSesTargetsCodec},
      // 30 Hz frames: a deadline of 3 frames
      {"domo_ports/CameraFrameInfo", sizeof(CameraFrameInfo), &domo_msgs_msg_dds__CameraFrame__desc, controlState(100),
       makeCameraFrameCodec},
      // 230 kB in 16 fragments: reliable, so a lost fragment is resent rather than the image lost
      {"domo_ports/Image", sizeof(Image), &sensor_msgs_msg_dds__Image__desc,
       PortQos{Reliability::reliable, 1, false, 100 * kMs, 100 * kMs, 0}, makeImageCodec},
      // events: every one arrives; a late subscriber learns the current stage
      {"domo_ports/SkillStatus", sizeof(SkillStatus), &domo_msgs_msg_dds__SkillStatus__desc,
       PortQos{Reliability::reliable, 8, true, 0, 0, 0}, makeSkillStatusCodec},
      {"domo_ports/TraceLine", sizeof(TraceLine), &std_msgs_msg_dds__String__desc,
       PortQos{Reliability::reliable, 256, false, 0, 0, 0}, makeTraceLineCodec},
      // a request older than 2 s is not acted on
      {"domo_ports/SpeechCommand", sizeof(SpeechCommand), &domo_msgs_msg_dds__SpeechCommand__desc,
       PortQos{Reliability::reliable, 8, false, 0, 2000 * kMs, 0}, makeSpeechCommandCodec},
  }};
  return table;
}

const Binding kBlob{"", 0, &domo_msgs_msg_dds__Blob__desc, PortQos{Reliability::reliable, 16, false, 0, 0, 0},
                    makeBlobCodec};

}  // namespace

const Binding& bindingFor(const slate::PortType& type) noexcept {
  for (const Binding& b : typed()) {
    if (b.port_type == type.name && b.size == type.size) return b;
  }
  return kBlob;
}

}  // namespace domo::ports::dds
