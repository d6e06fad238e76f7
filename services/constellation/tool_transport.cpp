// --transport / --interface / --discovery-server / --no-shared-memory for the CLI's tools.
#include "tool_transport.h"

#include <stdexcept>

namespace cs {

void add_tool_transport_options(CLI::App* cmd, ToolTransportOptions& o) {
  cmd->add_option("--transport", o.transport, "DDS transport profile of the run (default shm)")
      ->check(CLI::IsMember(transport_names()));
  cmd->add_option("--interface", o.interface, "lan, discovery-server: interface name or IPv4 address");
  cmd->add_option("--discovery-server", o.discovery_server,
                  "discovery-server: IPV4:PORT of the run's server");
  cmd->add_flag("--no-shared-memory", o.no_shared_memory, "lan, discovery-server: UDP only");
  cmd->add_option("--security-dir", o.security_dir,
                  "DDS Security: the run's PKI folder (<out>/security of a `constellation run --secure`)");
  cmd->add_option("--identity", o.identity,
                  "DDS Security: the identity to use in it (default: " + o.identity + ")");
}

void apply_tool_transport(const ToolTransportOptions& o, dds::ParticipantOptions& po) {
  const auto kind = parse_transport(o.transport);
  if (!kind) throw std::runtime_error("unknown transport '" + o.transport + "'");
  po.transport.kind = *kind;
  po.transport.interface = o.interface;
  po.transport.shared_memory = !o.no_shared_memory;
  if (*kind == Transport::kDiscoveryServer) {
    if (o.discovery_server.empty()) {
      throw std::runtime_error(
          "--transport discovery-server needs --discovery-server IPV4:PORT (the run's "
          "launcher prints it)");
    }
    po.transport.discovery_server = o.discovery_server;
  }
  if (*kind == Transport::kLan && o.interface.empty()) {
    throw std::runtime_error("--transport lan needs --interface NAME");
  }
  if (!o.security_dir.empty()) {
    po.transport.kind = effective_transport(po.transport.kind, /*secure=*/true, /*restarts=*/false);
    po.security_dir = o.security_dir;
    po.security_identity = o.identity;
  }
}

}  // namespace cs
