// Where the processes of a run go (`constellation run --hosts hosts.yaml`, docs/deployment.md): named hosts
// with their address and the command prefix that starts a program there (ssh, ip netns exec, or nothing),
// and the placement of supervisor, environment, recorder, discovery server and each satellite.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "scenario/scenario.h"

namespace cs {

struct HostSpec {
  std::string name;
  std::string address;            // the IPv4 address (or interface name) DDS binds to on that host
  std::vector<std::string> exec;  // argv prefix that runs a command there; empty: on the launcher's host
};

struct HostPlan {
  std::string source_path;
  std::vector<HostSpec> hosts;
  std::map<std::string, std::string> host_of_process;  // "supervisor", "satellite/sat-1", ... -> host name
  std::string discovery_server_host;                   // where the launcher starts fast-discovery-server
  std::string launcher_address;  // the launcher's own address (progress); empty: no progress reader
  bool shared_memory = true;     // processes placed on one host may share memory

  const HostSpec& host(const std::string& name) const;
  const HostSpec& host_for(const std::string& process_name) const;
};

// Reads and checks a host plan against the scenario (every satellite placed, every host known). Throws
// ScenarioError naming the file, line and key.
HostPlan load_host_plan(const std::string& path, const Scenario& sc);
HostPlan load_host_plan_text(const std::string& text, const std::string& display_name, const Scenario& sc);

}  // namespace cs
