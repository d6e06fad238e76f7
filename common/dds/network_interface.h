// The IPv4 address DDS binds to on a host: an interface named by the user (eth0) or an address given as is.
// Multi-host profiles (lan, discovery-server) whitelist exactly this address (docs/deployment.md).
#pragma once
#include <string>

namespace cs::dds {

// "eth0" -> its IPv4 address; "10.0.0.2" -> itself (it must be one of this host's addresses);
// "" -> "127.0.0.1". Throws std::runtime_error naming the interface and listing the host's interfaces.
std::string ipv4_of_interface(const std::string& name_or_address);

// "10.0.0.1:11811" -> {"10.0.0.1", 11811}; throws std::runtime_error on anything else.
struct Ipv4Endpoint {
  std::string address;
  int port = 0;
};
Ipv4Endpoint parse_ipv4_endpoint(const std::string& text);

}  // namespace cs::dds
