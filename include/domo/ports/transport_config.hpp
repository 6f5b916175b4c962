#pragma once
// Choosing the transport by configuration, not by code (docs/ports.md): the same module code runs on
// a LocalTransport or on DDS.
//
//   DOMO_TRANSPORT   local (default) | dds
//   DOMO_DDS_DOMAIN  DDS domain id, 0-232 (default 0)
//   DOMO_DDS_CONFIG  a Cyclone DDS XML file (e.g. data/cyclonedds/lan.xml); default: one machine,
//                    loopback, no multicast (loopbackConfig())
#include <cstdint>
#include <memory>
#include <string>

#include "domo/slate/port.hpp"

namespace domo::ports {

enum class TransportKind : std::uint8_t { local, dds };

struct TransportConfig {
  TransportKind kind = TransportKind::local;
  std::uint32_t domain_id = 0;
  std::string dds_config_file;  // empty: loopback
};

/// The configuration from DOMO_TRANSPORT, DOMO_DDS_DOMAIN and DOMO_DDS_CONFIG. Throws
/// std::invalid_argument naming the variable for a bad value.
TransportConfig transportConfigFromEnvironment();

/// A LocalTransport or a DdsTransport. Throws std::invalid_argument if DDS is asked for and libdomo
/// was built without Cyclone DDS, or the config file cannot be read.
std::unique_ptr<slate::Transport> makeTransport(const TransportConfig& config);

/// Whether this libdomo has the DDS transport (it is built when Cyclone DDS is found).
bool ddsAvailable() noexcept;

}  // namespace domo::ports
