// Small accessors of the plain scenario data: satellite lookup by id and transport names.
#include "scenario/scenario.h"

#include <cmath>
#include <limits>

namespace cs {

std::uint64_t step_at_or_after(double t_s, double step_s) {
  const double x = std::ceil(t_s / step_s - 1e-9);
  if (!(x > 0)) return 0;
  if (x >= 1.8e19) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(x);
}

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
