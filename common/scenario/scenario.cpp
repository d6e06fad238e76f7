// Small accessors of the plain scenario data: satellite lookup by id and transport names.
#include "scenario/scenario.h"

namespace cs {

const SatelliteSpec* Scenario::find(const std::string& id) const {
  for (const auto& s : satellites) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

const char* to_string(Transport t) {
  switch (t) {
    case Transport::kShm:
      return "shm";
    case Transport::kUdpLocalhost:
      return "udp-localhost";
    case Transport::kUdp:
      return "udp";
  }
  return "unknown";
}

}  // namespace cs
