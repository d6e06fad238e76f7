// The DDS transport options of the CLI's own participants (inject, replay): the same profiles as a run's
// processes (docs/deployment.md), so that a tool reaches a run wherever it was deployed.
#pragma once
#include <string>

#include <CLI/CLI.hpp>

#include "dds/run_participant.h"

namespace cs {

struct ToolTransportOptions {
  std::string transport = "shm";
  std::string interface;
  std::string discovery_server;
  bool no_shared_memory = false;
  // DDS Security: the run's PKI folder (<out>/security of a secure run) and the identity to use in it.
  std::string security_dir;
  std::string identity = "inject";
};

void add_tool_transport_options(CLI::App* cmd, ToolTransportOptions& o);
// Fills the transport of a participant; throws std::runtime_error on an option that cannot work.
void apply_tool_transport(const ToolTransportOptions& o, dds::ParticipantOptions& po);

}  // namespace cs
