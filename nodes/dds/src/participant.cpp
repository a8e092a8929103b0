// The DDS participant and the pipeline's topic names (mcpl/dds/participant.hpp).
#include "mcpl/dds/participant.hpp"

#include <cctype>

namespace mcpl::dds {

std::string loopback_config() {
  // Unicast discovery needs a participant index per process (its ports); "auto" takes the first
  // free one of 0..MaxAutoParticipantIndex, and the peer list makes each process probe them all.
  return "<CycloneDDS><Domain Id=\"any\">"
         "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces><AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>"
         "<Peers><Peer Address=\"127.0.0.1\"/></Peers></Discovery>"
         "</Domain></CycloneDDS>";
}

dds_return_t check(dds_return_t rc, const std::string& what) {
  if (rc < 0) throw DdsError("dds: " + what + ": " + dds_strretcode(rc));
  return rc;
}

Participant::Participant(const ParticipantOptions& o) : domain_(o.domain) {
  if (o.domain < 0 || o.domain > 232) throw DdsError("dds: domain " + std::to_string(o.domain) + " is not a DDS domain id (0 to 232)");
  const auto id = static_cast<dds_domainid_t>(o.domain);
  if (o.loopback) {
    // A second participant of this process on the domain shares the domain the first made
    // (Cyclone has one per id and process): not an error, but the first must outlive it.
    const dds_entity_t d = dds_create_domain(id, loopback_config().c_str());
    if (d != DDS_RETCODE_PRECONDITION_NOT_MET) domain_handle_ = Entity(check(d, "creating domain " + std::to_string(o.domain) + " on loopback"));
  }
  participant_ = Entity(check(dds_create_participant(id, nullptr, nullptr), "creating a participant on domain " + std::to_string(o.domain)));
}

std::string slave_topic(const std::string& camera) { return "rt/slave_" + camera; }

void check_camera_name(const std::string& camera) {
  bool ok = !camera.empty() && camera.size() <= 64;
  for (char c : camera) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!ok) throw DdsError("dds: camera name '" + camera + "' cannot name a topic (letters, digits and '_', at most 64)");
}

}  // namespace mcpl::dds
