// The deployment keys of issue 7 (docs/deployment.md): run.transport and its settings, security, and the host
// plan of `constellation run --hosts` — values carried, defaults, and errors naming file, line and key.
#include <gtest/gtest.h>

#include <string>

#include "scenario/host_plan.h"
#include "scenario/scenario_loader.h"

namespace cs {
namespace {

const std::string kHead =
    "name: t\n"
    "epoch: 2012-01-01T00:00:00Z\n"
    "step_s: 1\n"
    "duration_s: 100\n"
    "satellites:\n"
    "  - {id: a, mass_kg: 10, orbit: {elements: {altitude_m: 500e3, i_deg: 51.7}}}\n"
    "  - {id: b, mass_kg: 10, orbit: {elements: {altitude_m: 500e3, i_deg: 51.7, true_anomaly_deg: 1}}}\n";

ScenarioError error_of(const std::string& yaml, const ScenarioOverrides& o = {}) {
  try {
    load_scenario_text(yaml, "s.yaml", o);
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return ScenarioError("", 0, 0, "", "");
}

TEST(DeploymentKeys, DefaultsKeepEverythingOnThisHost) {
  const Scenario sc = load_scenario_text(kHead, "s.yaml");
  EXPECT_EQ(sc.run.transport.kind, Transport::kShm);
  EXPECT_EQ(sc.run.transport.discovery_server, "auto");
  EXPECT_TRUE(sc.run.transport.shared_memory);
  EXPECT_FALSE(sc.run.security);
}

TEST(DeploymentKeys, TransportSettingsAndSecurityAreCarried) {
  const Scenario sc =
      load_scenario_text(kHead +
                             "security: on\nrun: {transport: discovery-server, interface: lo, "
                             "discovery_server: 10.0.0.1:11811, shared_memory: false}\n",
                         "s.yaml");
  EXPECT_EQ(sc.run.transport.kind, Transport::kDiscoveryServer);
  EXPECT_EQ(sc.run.transport.interface, "lo");
  EXPECT_EQ(sc.run.transport.discovery_server, "10.0.0.1:11811");
  EXPECT_FALSE(sc.run.transport.shared_memory);
  EXPECT_TRUE(sc.run.security);
  for (const auto& name : transport_names()) {
    EXPECT_EQ(to_string(*parse_transport(name)), name);
  }
  EXPECT_FALSE(parse_transport("carrier-pigeon"));
}

TEST(DeploymentKeys, ErrorsNameTheKey) {
  ScenarioError e = error_of(kHead + "run: {transport: lan}\n");
  EXPECT_EQ(e.line(), 8);
  EXPECT_NE(std::string(e.what()).find("needs run.interface"), std::string::npos) << e.what();
  e = error_of(kHead + "run: {transport: discovery-server, discovery_server: 10.0.0.1}\n");
  EXPECT_EQ(e.key(), "run.discovery_server");
  e = error_of(kHead + "run: {transport: multicast-everywhere}\n");
  EXPECT_EQ(e.key(), "run.transport");
  e = error_of(kHead + "security: maybe\n");
  EXPECT_EQ(e.key(), "security");
  ScenarioOverrides o;
  o.discovery_server = "nowhere";
  e = error_of(kHead, o);
  EXPECT_EQ(e.file(), "command line");
}

TEST(DeploymentKeys, RestartOnFailureKeys) {
  Scenario sc = load_scenario_text(kHead, "s.yaml");
  EXPECT_FALSE(sc.run.restart_on_failure);
  EXPECT_EQ(sc.run.checkpoint_every_steps, 50);
  EXPECT_EQ(sc.run.max_restarts_per_satellite, 3);
  sc = load_scenario_text(
      kHead + "run: {restart_on_failure: true, checkpoint_every_steps: 7, max_restarts_per_satellite: 1}\n",
      "s.yaml");
  EXPECT_TRUE(sc.run.restart_on_failure);
  EXPECT_EQ(sc.run.checkpoint_every_steps, 7);
  EXPECT_EQ(sc.run.max_restarts_per_satellite, 1);
  EXPECT_EQ(sc.run.transport.kind, Transport::kLocal);  // shm with restarts: local (scenario.h)
  ScenarioOverrides o;
  o.restart_on_failure = true;
  EXPECT_TRUE(load_scenario_text(kHead, "s.yaml", o).run.restart_on_failure);
  // The steps after a mark come again from the partners' histories: a mark at least every 500 steps.
  ScenarioError e = error_of(kHead + "run: {checkpoint_every_steps: 501}\n");
  EXPECT_EQ(e.key(), "run.checkpoint_every_steps");
  EXPECT_EQ(e.line(), 8);
  e = error_of(kHead + "run: {checkpoint_every_steps: 0}\n");
  EXPECT_EQ(e.key(), "run.checkpoint_every_steps");
  e = error_of(kHead + "run: {restart_on_failure: sometimes}\n");
  EXPECT_EQ(e.key(), "run.restart_on_failure");
  e = error_of(kHead + "run: {max_restarts_per_satellite: -1}\n");
  EXPECT_EQ(e.key(), "run.max_restarts_per_satellite");
}

// shm alone is not enough for security or restarts (Fast DDS 2.9.1, scenario.h): those take local; any
// other transport is kept as chosen.
TEST(DeploymentKeys, EffectiveTransport) {
  EXPECT_EQ(effective_transport(Transport::kShm, false, false), Transport::kShm);
  EXPECT_EQ(effective_transport(Transport::kShm, true, false), Transport::kLocal);
  EXPECT_EQ(effective_transport(Transport::kShm, false, true), Transport::kLocal);
  EXPECT_EQ(effective_transport(Transport::kShm, true, true), Transport::kLocal);
  for (Transport t : {Transport::kUdpLocalhost, Transport::kUdp, Transport::kLocal, Transport::kLan,
                      Transport::kDiscoveryServer}) {
    EXPECT_EQ(effective_transport(t, true, true), t);
  }
}

TEST(HostPlan, PlacesEveryProcess) {
  const Scenario sc = load_scenario_text(kHead, "s.yaml");
  const HostPlan p = load_host_plan_text(
      "launcher_address: 10.0.0.254\nshared_memory: false\n"
      "hosts:\n  g: {address: 10.0.0.1, exec: ip netns exec g}\n  h: {address: 10.0.0.2, exec: [ssh, -tt, "
      "h]}\n"
      "place: {supervisor: g, environment: g, recorder: h, satellites: {default: h, a: g}}\n",
      "hosts.yaml", sc);
  EXPECT_EQ(p.host_for("satellite/a").name, "g");
  EXPECT_EQ(p.host_for("satellite/b").name, "h");
  EXPECT_EQ(p.host_for("recorder").address, "10.0.0.2");
  EXPECT_EQ(p.discovery_server_host, "g");  // the supervisor's by default
  EXPECT_EQ(p.host("g").exec, (std::vector<std::string>{"ip", "netns", "exec", "g"}));
  EXPECT_EQ(p.host("h").exec, (std::vector<std::string>{"ssh", "-tt", "h"}));
  EXPECT_FALSE(p.shared_memory);
  EXPECT_EQ(p.launcher_address, "10.0.0.254");
}

TEST(HostPlan, ErrorsNameFileLineAndKey) {
  const Scenario sc = load_scenario_text(kHead, "s.yaml");
  const std::string hosts = "hosts:\n  g: {address: 10.0.0.1}\n";
  auto error = [&](const std::string& text) {
    try {
      load_host_plan_text(text, "hosts.yaml", sc);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error(hosts + "place: {supervisor: g, environment: g, recorder: x, satellites: g}\n")
                .find("hosts.yaml:3:"),
            std::string::npos);
  EXPECT_NE(error(hosts + "place: {supervisor: g, environment: g, recorder: g, satellites: {a: g}}\n")
                .find("satellite 'b'"),
            std::string::npos);
  EXPECT_NE(error(hosts + "place: {supervisor: g, environment: g, recorder: g, satellites: {zz: g}}\n")
                .find("key 'place.satellites.zz'"),
            std::string::npos);
  EXPECT_NE(error(hosts + "place: {supervisor: g, environment: g, satellites: g}\n").find("recorder"),
            std::string::npos);
  EXPECT_NE(error("hosts: [g]\nplace: {}\n").find("hosts.yaml:1:"), std::string::npos);
}

}  // namespace
}  // namespace cs
