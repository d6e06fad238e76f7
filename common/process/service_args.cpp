// Scenario fingerprint: SHA-256 over the file bytes and the command-line overrides.
#include "process/service_args.h"

#include <fstream>
#include <sstream>

#include "digest/sha256_text.h"

namespace cs {

std::string scenario_fingerprint(const std::string& path, const ScenarioOverrides& o) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  text << "\n#overrides";
  if (o.duration_s) text << " duration=" << *o.duration_s;
  if (o.debug_publish_jitter_us) text << " jitter=" << *o.debug_publish_jitter_us;
  if (o.restart_on_failure) text << " restart=" << *o.restart_on_failure;
  return sha256_hex(text.str());
}

}  // namespace cs
