// The default Cyclone DDS configuration of DdsTransport: one machine, no multicast (docs/ports.md).
#include "domo/ports/dds_transport.hpp"

namespace domo::ports {

std::string loopbackConfig() {
  // Loopback only; with multicast off, discovery is unicast to the participant ports of this
  // machine (participant indices 0-19, so up to 20 processes per domain). The 2 s lease drops a
  // killed process's writers from liveliness 2 s after its last message (its deadline notices
  // sooner).
  return "<CycloneDDS><Domain id=\"any\">"
         "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>19</MaxAutoParticipantIndex>"
         "<Peers><Peer address=\"127.0.0.1\"/></Peers><LeaseDuration>2 s</LeaseDuration></Discovery>"
         "</Domain></CycloneDDS>";
}

}  // namespace domo::ports
