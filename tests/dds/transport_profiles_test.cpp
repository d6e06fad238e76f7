// The transport profiles: deploy/profiles/*.xml load in Fast DDS and say what the code does for the same
// profile (participant_qos), so that other DDS tools given the XML see a run; the code's settings per profile
// (no multicast locators for local / discovery-server, one whitelisted address, the discovery server's GUID).
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <gtest/gtest.h>

#include "dds/network_interface.h"
#include "dds/run_participant.h"
#include "dds/service_timing.h"

namespace cs::dds {
namespace {

const std::string kProfiles = std::string(CS_SOURCE_DIR) + "/deploy/profiles/";

fdds::DomainParticipantQos from_xml(const std::string& file, const std::string& profile) {
  auto* f = fdds::DomainParticipantFactory::get_instance();
  EXPECT_EQ(f->load_XML_profiles_file(kProfiles + file), ReturnCode_t::RETCODE_OK) << file;
  fdds::DomainParticipantQos q;
  EXPECT_EQ(f->get_participant_qos_from_profile(profile, q), ReturnCode_t::RETCODE_OK) << profile;
  // Each file is a default profile (for FASTRTPS_DEFAULT_PROFILES_FILE): keep the code's QoS from Fast DDS's.
  f->set_default_participant_qos(fdds::PARTICIPANT_QOS_DEFAULT);
  return q;
}

std::vector<std::string> udp_whitelist(const fdds::DomainParticipantQos& q) {
  for (const auto& t : q.transport().user_transports) {
    if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      return u->interfaceWhiteList;
    }
  }
  return {};
}

std::string first_address(const eprosima::fastrtps::rtps::LocatorList_t& l) {
  return l.empty() ? "" : eprosima::fastrtps::rtps::IPLocator::ip_to_string(*l.begin());
}

ParticipantOptions options(Transport kind) {
  ParticipantOptions o;
  o.transport.kind = kind;
  return o;
}

TEST(TransportProfiles, LocalXmlMatchesTheCode) {
  const auto xml = from_xml("local.xml", "local");
  const auto code = participant_qos(options(Transport::kLocal));
  EXPECT_FALSE(xml.transport().use_builtin_transports);
  EXPECT_FALSE(code.transport().use_builtin_transports);
  EXPECT_EQ(xml.transport().user_transports.size(), code.transport().user_transports.size());
  EXPECT_EQ(udp_whitelist(xml), udp_whitelist(code));
  EXPECT_EQ(udp_whitelist(code), std::vector<std::string>{"127.0.0.1"});
  for (const auto* q : {&xml, &code}) {
    EXPECT_EQ(first_address(q->wire_protocol().builtin.metatrafficUnicastLocatorList), "127.0.0.1");
    EXPECT_EQ(first_address(q->wire_protocol().builtin.initialPeersList), "127.0.0.1");
    EXPECT_TRUE(q->wire_protocol().builtin.metatrafficMulticastLocatorList.empty());
  }
}

TEST(TransportProfiles, DiscoveryServerXmlMatchesTheCode) {
  const auto xml = from_xml("discovery-server.xml", "discovery-server");
  ParticipantOptions o = options(Transport::kDiscoveryServer);
  o.transport.discovery_server = "127.0.0.1:11811";
  const auto code = participant_qos(o);
  for (const auto* q : {&xml, &code}) {
    const auto& d = q->wire_protocol().builtin.discovery_config;
    EXPECT_EQ(d.discoveryProtocol, eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT);
    ASSERT_EQ(d.m_DiscoveryServers.size(), 1u);
    eprosima::fastrtps::rtps::GuidPrefix_t expected;
    eprosima::fastrtps::rtps::get_server_client_default_guidPrefix(kDiscoveryServerId, expected);
    EXPECT_EQ(d.m_DiscoveryServers.front().guidPrefix, expected);
    EXPECT_EQ(first_address(d.m_DiscoveryServers.front().metatrafficUnicastLocatorList), "127.0.0.1");
    EXPECT_EQ(d.m_DiscoveryServers.front().metatrafficUnicastLocatorList.begin()->port, 11811u);
    EXPECT_EQ(first_address(q->wire_protocol().builtin.metatrafficUnicastLocatorList), "127.0.0.1");
  }
  EXPECT_EQ(udp_whitelist(xml), udp_whitelist(code));
}

TEST(TransportProfiles, LanAndShmXmlLoad) {
  const auto lan = from_xml("lan.xml", "lan");
  EXPECT_EQ(udp_whitelist(lan), (std::vector<std::string>{"192.168.1.10", "127.0.0.1"}));
  auto* f = fdds::DomainParticipantFactory::get_instance();
  EXPECT_EQ(f->load_XML_profiles_file(kProfiles + "shm-only.xml"), ReturnCode_t::RETCODE_OK);
}

TEST(TransportProfiles, LanBindsTheNamedInterface) {
  ParticipantOptions o = options(Transport::kLan);
  o.transport.interface = "lo";
  EXPECT_EQ(udp_whitelist(participant_qos(o)), std::vector<std::string>{"127.0.0.1"});
  o.transport.interface = "no-such-if0";
  EXPECT_THROW(participant_qos(o), std::runtime_error);
}

TEST(TransportProfiles, DiscoveryServerNeedsAnAddress) {
  ParticipantOptions o = options(Transport::kDiscoveryServer);  // "auto": only the launcher resolves it
  EXPECT_THROW(participant_qos(o), std::runtime_error);
  o.transport.discovery_server = "10.0.0.1";
  EXPECT_THROW(participant_qos(o), std::runtime_error);
  EXPECT_EQ(parse_ipv4_endpoint("10.0.0.1:11811").port, 11811);
  EXPECT_THROW(parse_ipv4_endpoint("10.0.0.300:1"), std::runtime_error);
  EXPECT_EQ(ipv4_of_interface(""), "127.0.0.1");
  EXPECT_EQ(ipv4_of_interface("127.0.0.1"), "127.0.0.1");
}

// Fast DDS gives a participant without an explicit id the first free port after at most mutation_tries
// attempts (100 by default): a run of more participants than that on one host must try further.
TEST(TransportProfiles, FreePortSearchCoversTheRun) {
  for (Transport t : {Transport::kShm, Transport::kLocal, Transport::kUdpLocalhost}) {
    ParticipantOptions o = options(t);
    o.expected_participants = 16;
    EXPECT_EQ(participant_qos(o).wire_protocol().builtin.mutation_tries, 100u);
    o.expected_participants = 264;  // 256 satellites and the services
    EXPECT_GE(participant_qos(o).wire_protocol().builtin.mutation_tries, 264u + kInitialPeersMargin);
  }
}

}  // namespace
}  // namespace cs::dds
