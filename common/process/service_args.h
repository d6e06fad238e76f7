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
  std::string transport_name;  // shm | udp-localhost | udp
};

inline void add_service_args(CLI::App& app, ServiceArgs& a) {
  app.add_option("--scenario", a.scenario_path, "scenario YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--run-id", a.run_id, "identifier of the run (every process of one run uses the same)");
  app.add_option("--domain", a.overrides.domain_id, "DDS domain id (overrides run.domain_id)");
  app.add_option("--duration", a.overrides.duration_s,
                 "simulated duration in seconds (overrides duration_s)");
  app.add_option("--realtime", a.overrides.realtime_factor, "pace at this multiple of real time (0 = batch)");
  app.add_option("--transport", a.transport_name, "DDS transport: shm | udp-localhost | udp")
      ->check(CLI::IsMember({"shm", "udp-localhost", "udp"}));
  app.add_option("--debug-publish-jitter-us", a.overrides.debug_publish_jitter_us,
                 "debug: random delay up to this many microseconds before each state publication");
}

inline void resolve_transport(ServiceArgs& a) {
  if (a.transport_name == "shm") a.overrides.transport = Transport::kShm;
  if (a.transport_name == "udp-localhost") a.overrides.transport = Transport::kUdpLocalhost;
  if (a.transport_name == "udp") a.overrides.transport = Transport::kUdp;
}

// Fingerprint of what a process loaded: file bytes plus the overrides (all processes must agree).
std::string scenario_fingerprint(const std::string& path, const ScenarioOverrides& o);

}  // namespace cs
