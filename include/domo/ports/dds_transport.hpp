#pragma once
// DdsTransport: Slate ports across processes and machines over Eclipse Cyclone DDS (docs/ports.md).
// A port topic "a/b" is the DDS topic "rt/a/b" (the ROS 2 convention). Ports of the message types of
// messages.hpp use ROS 2 message layouts (sensor_msgs/JointState, ...), so a ROS 2 node can listen;
// any other fixed-size type travels as domo_msgs/Blob with its type name and size, checked on
// receipt. Every message that is malformed, of another type or older than the port's maximum age
// is discarded and counted (PortLink), never handed to the module.
//
// Setup (construction, setQos, advertise, subscribe) may allocate and throws slate::DeclarationError
// for bad topics and type mismatches, std::runtime_error when DDS fails. write() and read() do not
// allocate in libdomo's code (Cyclone DDS allocates inside dds_write and dds_take) and never throw.
// Cyclone DDS headers are not included here.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "domo/ports/qos.hpp"
#include "domo/slate/port.hpp"

namespace domo::ports {

struct DdsTransportParams {
  std::uint32_t domain_id = 0;  // systems on different domain ids do not hear each other (0-232)
  /// Cyclone DDS configuration: XML, or "file://..." URIs, as CYCLONEDDS_URI takes them. Empty:
  /// CYCLONEDDS_URI if it is set, else the single-machine configuration loopbackConfig(). A domain
  /// exists once per process: further transports on the same domain id share the first one's
  /// configuration.
  std::string config;
};

/// One machine, no multicast: loopback interface, unicast discovery to the local participants, a
/// participant lease of 2 s.
std::string loopbackConfig();

class DdsTransport final : public slate::Transport {
 public:
  explicit DdsTransport(DdsTransportParams params = {});
  ~DdsTransport() override;
  DdsTransport(const DdsTransport&) = delete;
  DdsTransport& operator=(const DdsTransport&) = delete;

  /// The QoS of a topic's future writers and readers in this transport (call before advertise or
  /// subscribe). Without it a topic uses its message type's default (defaultQos). Throws
  /// slate::DeclarationError for a depth of 0 or a negative time.
  void setQos(const std::string& topic, const PortQos& qos);
  /// The QoS a topic of that type gets.
  PortQos qos(const std::string& topic, const slate::PortType& type) const;

  std::unique_ptr<slate::PortWriterChannel> advertise(const std::string& topic, const slate::PortType& type) override;
  /// The reader keeps the last `depth` messages (DDS KEEP_LAST history).
  std::unique_ptr<slate::PortReaderChannel> subscribe(const std::string& topic, const slate::PortType& type,
                                                      std::size_t depth) override;

  std::uint32_t domainId() const noexcept;
  /// Port topics opened on this transport (inspection).
  std::vector<std::string> topics() const;

  /// "rt/<topic>" (a leading '/' is dropped); throws slate::DeclarationError for a name that is not a
  /// ROS 2 topic name (letters, digits, '_' and '/', not starting with a digit, no "//", no trailing '/').
  static std::string ddsTopicName(const std::string& topic);
  /// The DDS type of a port type: "sensor_msgs::msg::dds_::JointState_", ..., "domo_msgs::msg::dds_::Blob_".
  static std::string ddsTypeName(const slate::PortType& type);
  /// The default QoS of a message type (docs/ports.md, "QoS").
  static PortQos defaultQos(const slate::PortType& type);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace domo::ports
