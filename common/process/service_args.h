// Command-line options shared by the run's processes (satellite, environment, supervisor): which scenario,
// which run, and the overrides that `constellation run` passes on, so that every process loads the same
// thing.
#pragma once
#include <string>

#include <CLI/CLI.hpp>

#include "scenario/scenario_loader.h"

namespace cs {

struct ServiceArgs {
  std::string scenario_path;
  std::string run_id = "local";
  ScenarioOverrides overrides;
  std::string transport_name;  // one of transport_names()
  bool no_shared_memory = false;
};

inline void add_service_args(CLI::App& app, ServiceArgs& a) {
  app.add_option("--scenario", a.scenario_path, "scenario YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--run-id", a.run_id, "identifier of the run (every process of one run uses the same)");
  app.add_option("--domain", a.overrides.domain_id, "DDS domain id (overrides run.domain_id)");
  app.add_option("--duration", a.overrides.duration_s,
                 "simulated duration in seconds (overrides duration_s)");
  app.add_option("--realtime", a.overrides.realtime_factor, "pace at this multiple of real time (0 = batch)");
  app.add_option("--transport", a.transport_name, "DDS transport profile (docs/deployment.md)")
      ->check(CLI::IsMember(transport_names()));
  app.add_option("--interface", a.overrides.interface,
                 "lan, discovery-server: network interface (name or IPv4 address) DDS uses");
  app.add_option("--discovery-server", a.overrides.discovery_server,
                 "discovery-server: IPV4:PORT of the run's discovery server");
  app.add_flag("--no-shared-memory", a.no_shared_memory,
               "lan, discovery-server: no shared memory, every byte goes over UDP");
  app.add_option("--security-dir", a.overrides.security_dir,
                 "DDS Security: the run's PKI folder (made by `constellation run --secure`)");
  app.add_option("--restart-on-failure", a.overrides.restart_on_failure,
                 "true: a dead satellite is restarted from its checkpoint (satellites journal their steps, "
                 "peers wait for it)");
  app.add_option("--debug-publish-jitter-us", a.overrides.debug_publish_jitter_us,
                 "debug: random delay up to this many microseconds before each state publication");
}

inline void resolve_transport(ServiceArgs& a) {
  if (!a.transport_name.empty()) a.overrides.transport = parse_transport(a.transport_name);
  if (a.no_shared_memory) a.overrides.shared_memory = false;
}

// Fingerprint of what a process loaded: file bytes plus the overrides (all processes must agree).
std::string scenario_fingerprint(const std::string& path, const ScenarioOverrides& o);

}  // namespace cs
