// Interface name -> IPv4 address (getifaddrs), and IPV4:PORT parsing, for the multi-host transport profiles.
#include "dds/network_interface.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <cstdio>
#include <stdexcept>
#include <vector>

namespace cs::dds {

std::string ipv4_of_interface(const std::string& name_or_address) {
  if (name_or_address.empty()) return "127.0.0.1";
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) throw std::runtime_error("cannot list the network interfaces (getifaddrs)");
  std::string found;
  std::vector<std::string> seen;
  for (ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {0};
    ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr, text, sizeof text);
    seen.push_back(std::string(i->ifa_name) + " " + text);
    if (found.empty() && (name_or_address == i->ifa_name || name_or_address == text)) found = text;
  }
  ::freeifaddrs(list);
  if (found.empty()) {
    std::string all;
    for (const auto& s : seen) all += (all.empty() ? "" : ", ") + s;
    throw std::runtime_error("no IPv4 interface or address '" + name_or_address +
                             "' on this host (it has: " + all + ")");
  }
  return found;
}

Ipv4Endpoint parse_ipv4_endpoint(const std::string& text) {
  unsigned a = 0, b = 0, c = 0, d = 0, port = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%u.%u.%u.%u:%u%c", &a, &b, &c, &d, &port, &tail) != 5 || a > 255 ||
      b > 255 || c > 255 || d > 255 || port == 0 || port > 65535) {
    throw std::runtime_error("expected IPV4:PORT such as 10.0.0.1:11811, got '" + text + "'");
  }
  return {std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c) + "." + std::to_string(d),
          static_cast<int>(port)};
}

}  // namespace cs::dds
