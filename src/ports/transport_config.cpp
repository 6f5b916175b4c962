// makeTransport: LocalTransport or DdsTransport, chosen by configuration (docs/ports.md).
#include "domo/ports/transport_config.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "domo/slate/local_transport.hpp"
#ifdef DOMO_PORTS_WITH_DDS
#include "domo/ports/dds_transport.hpp"
#endif

namespace domo::ports {

TransportConfig transportConfigFromEnvironment() {
  TransportConfig c;
  if (const char* t = std::getenv("DOMO_TRANSPORT"); t != nullptr && *t != '\0') {
    const std::string v(t);
    if (v == "local") {
      c.kind = TransportKind::local;
    } else if (v == "dds") {
      c.kind = TransportKind::dds;
    } else {
      throw std::invalid_argument("DOMO_TRANSPORT='" + v + "': expected 'local' or 'dds'");
    }
  }
  if (const char* d = std::getenv("DOMO_DDS_DOMAIN"); d != nullptr && *d != '\0') {
    char* end = nullptr;
    const long id = std::strtol(d, &end, 10);
    if (end == d || *end != '\0' || id < 0 || id > 232) {
      throw std::invalid_argument(std::string("DOMO_DDS_DOMAIN='") + d + "': expected a domain id 0-232");
    }
    c.domain_id = static_cast<std::uint32_t>(id);
  }
  if (const char* f = std::getenv("DOMO_DDS_CONFIG"); f != nullptr) c.dds_config_file = f;
  return c;
}

bool ddsAvailable() noexcept {
#ifdef DOMO_PORTS_WITH_DDS
  return true;
#else
  return false;
#endif
}

std::unique_ptr<slate::Transport> makeTransport(const TransportConfig& config) {
  if (config.kind == TransportKind::local) return std::make_unique<slate::LocalTransport>();
#ifdef DOMO_PORTS_WITH_DDS
  DdsTransportParams p;
  p.domain_id = config.domain_id;
  if (!config.dds_config_file.empty()) {
    std::ifstream in(config.dds_config_file);
    if (!in) throw std::invalid_argument("DDS config file '" + config.dds_config_file + "' cannot be read");
    std::ostringstream text;
    text << in.rdbuf();
    p.config = text.str();
    if (p.config.empty()) throw std::invalid_argument("DDS config file '" + config.dds_config_file + "' is empty");
  }
  return std::make_unique<DdsTransport>(std::move(p));
#else
  throw std::invalid_argument(
      "the DDS transport was asked for, but this libdomo was built without Cyclone DDS (install cyclonedds-dev "
      "and cyclonedds-tools and reconfigure)");
#endif
}

}  // namespace domo::ports
