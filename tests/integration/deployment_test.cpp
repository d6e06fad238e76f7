// Deployment: the transport profiles and --hosts give the same state digest as the default single-host run.
// The multi-host tests build three network namespaces joined by veth pairs to a bridge on this machine
// (ip netns, as root; skipped otherwise), put the supervisor, environment, recorder and discovery server in
// one and the satellites in the other two, with shared memory off so that every byte crosses the veths; one
// variant adds tc netem loss (5 %) and delay. DDS domains 111-116.
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "cli_process.h"

namespace cs::test {
namespace {

const std::string kDefault = std::string(CS_SOURCE_DIR) + "/scenarios/default.yaml";
const std::string kDuration = "600";

std::string digest_of(const std::string& run_dir) {
  return read_json(run_dir + "/summary.json").value("state_digest", std::string("(none)"));
}

// The plain run everything is compared with: default transport, one host.
const std::string& plain_digest() {
  static const std::string digest = [] {
    const std::string out = temp_dir("deploy-plain");
    CliRun r = run_cli(
        {"run", kDefault, "--out", out + "/run", "--duration", kDuration, "--domain", "111", "--quiet"},
        out + "/cli.log", 180);
    EXPECT_EQ(r.exit_code, 0) << read_file(out + "/cli.log");
    return digest_of(out + "/run");
  }();
  return digest;
}

int sh(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); }

// Three namespaces <p>g, <p>a, <p>b with 10.231.N.1/2/3, each joined by a veth pair to a bridge that holds
// 10.231.N.254 (the launcher's own address, in the root namespace). Removed on destruction.
class NetnsHosts {
 public:
  NetnsHosts() {
    const int n = static_cast<int>(::getpid() % 200) + 20;
    prefix_ = "cs" + std::to_string(n);
    subnet_ = "10.231." + std::to_string(n) + ".";
    teardown();
    ok_ = sh("ip link add " + bridge() + " type bridge") == 0 &&
          sh("ip addr add " + subnet_ + "254/24 dev " + bridge()) == 0 &&
          sh("ip link set " + bridge() + " up") == 0;
    const char* names[] = {"g", "a", "b"};
    for (int i = 0; i < 3 && ok_; ++i) {
      const std::string ns = prefix_ + names[i], host_end = prefix_ + "h" + names[i],
                        ns_end = prefix_ + "n" + names[i];
      ok_ = sh("ip netns add " + ns) == 0 &&
            sh("ip link add " + host_end + " type veth peer name " + ns_end) == 0 &&
            sh("ip link set " + ns_end + " netns " + ns) == 0 &&
            sh("ip link set " + host_end + " master " + bridge()) == 0 &&
            sh("ip link set " + host_end + " up") == 0 &&
            sh("ip -n " + ns + " addr add " + subnet_ + std::to_string(i + 1) + "/24 dev " + ns_end) == 0 &&
            sh("ip -n " + ns + " link set " + ns_end + " up") == 0 &&
            sh("ip -n " + ns + " link set lo up") == 0;
      veths_.push_back(host_end);
    }
  }
  ~NetnsHosts() { teardown(); }

  bool ok() const { return ok_; }
  std::string ns(const char* which) const { return prefix_ + which; }
  std::string address(int i) const { return subnet_ + std::to_string(i); }
  std::string bridge() const { return prefix_ + "br"; }

  // 5 % packet loss (and 1 ms delay where the kernel has netem) on every packet into every namespace. Without
  // sch_netem (e.g. a minimal VM kernel) the loss is an nftables rule (numgen random) and there is no delay.
  // Returns what was applied, empty when nothing could be.
  std::string add_loss_and_delay() {
    bool netem = true;
    for (const auto& v : veths_)
      netem = netem && sh("tc qdisc add dev " + v + " root netem loss 5% delay 1ms") == 0;
    if (netem) return "tc netem loss 5% delay 1ms";
    for (const auto& v : veths_) sh("tc qdisc del dev " + v + " root");
    for (const char* w : {"g", "a", "b"}) {
      const std::string in = "ip netns exec " + ns(w) + " nft ";
      if (sh(in + "add table inet csloss") != 0 ||
          sh(in + "'add chain inet csloss in { type filter hook input priority 0; }'") != 0 ||
          sh(in + "'add rule inet csloss in iifname != lo numgen random mod 100 < 5 drop'") != 0) {
        return "";
      }
    }
    return "nftables: 5% of the packets into each namespace dropped (no netem in this kernel: no delay)";
  }

  std::string write_hosts_yaml(const std::string& dir) const {
    const std::string path = dir + "/hosts.yaml";
    std::ofstream f(path);
    f << "# three network namespaces on this machine (tests/integration/deployment_test.cpp)\n"
      << "launcher_address: " << subnet_ << "254\n"
      << "shared_memory: false\n"
      << "hosts:\n"
      << "  ground: {address: " << address(1) << ", exec: ip netns exec " << ns("g") << "}\n"
      << "  host-a: {address: " << address(2) << ", exec: ip netns exec " << ns("a") << "}\n"
      << "  host-b: {address: " << address(3) << ", exec: ip netns exec " << ns("b") << "}\n"
      << "place:\n"
      << "  supervisor: ground\n  environment: ground\n  recorder: ground\n  discovery_server: ground\n"
      << "  satellites: {default: host-a, polar: host-b}\n";
    return path;
  }

 private:
  void teardown() {
    for (const char* w : {"g", "a", "b"}) sh("ip netns del " + prefix_ + w);
    for (const char* w : {"hg", "ha", "hb"}) sh("ip link del " + prefix_ + w);
    sh("ip link del " + bridge());
  }

  std::string prefix_, subnet_;
  std::vector<std::string> veths_;
  bool ok_ = false;
};

bool can_make_namespaces() { return ::geteuid() == 0 && sh("ip netns list") == 0; }

TEST(Deployment, DiscoveryServerStartedByTheLauncherGivesTheSameDigest) {
  const std::string out = temp_dir("deploy-ds");
  CliRun r = run_cli({"run", kDefault, "--out", out + "/run", "--duration", kDuration, "--domain", "112",
                      "--transport", "discovery-server"},
                     out + "/cli.log", 180);
  const std::string log = read_file(out + "/cli.log");
  ASSERT_EQ(r.exit_code, 0) << log;
  EXPECT_NE(log.find("discovery-server 127.0.0.1:11923"), std::string::npos) << log;
  EXPECT_NE(read_file(out + "/run/logs/discovery-server.log").find("Server is running"), std::string::npos);
  EXPECT_EQ(digest_of(out + "/run"), plain_digest());
  EXPECT_NE(sh("pgrep -f '[f]ast-discovery-server -i 0 -l 127.0.0.1 -p 11923'"), 0) << "server left behind";
}

TEST(Deployment, LocalProfileGivesTheSameDigest) {
  const std::string out = temp_dir("deploy-local");
  CliRun r = run_cli({"run", kDefault, "--out", out + "/run", "--duration", kDuration, "--domain", "113",
                      "--transport", "local", "--quiet"},
                     out + "/cli.log", 180);
  ASSERT_EQ(r.exit_code, 0) << read_file(out + "/cli.log");
  EXPECT_EQ(digest_of(out + "/run"), plain_digest());
}

TEST(Deployment, PrintCommandsListsEachHostsProcesses) {
  const std::string out = temp_dir("deploy-print");
  std::ofstream(out + "/hosts.yaml") << "hosts:\n  ground: {address: 10.0.0.1}\n  sats: {address: 10.0.0.2}\n"
                                     << "place: {supervisor: ground, environment: ground, recorder: ground,\n"
                                     << "        satellites: sats}\n";
  CliRun r = run_cli({"run", kDefault, "--out", out + "/run", "--domain", "114", "--hosts",
                      out + "/hosts.yaml", "--print-commands"},
                     out + "/cli.log", 30);
  const std::string text = read_file(out + "/cli.log");
  ASSERT_EQ(r.exit_code, 0) << text;
  EXPECT_NE(text.find("# on host ground"), std::string::npos) << text;
  EXPECT_NE(text.find("# on host sats"), std::string::npos) << text;
  EXPECT_NE(text.find("fast-discovery-server -i 0 -l 10.0.0.1 -p 11925"), std::string::npos) << text;
  EXPECT_NE(text.find("--discovery-server 10.0.0.1:11925"), std::string::npos) << text;
  EXPECT_NE(text.find("--interface 10.0.0.2"), std::string::npos) << text;
  EXPECT_TRUE(children_of(r.pid).empty());
}

TEST(Deployment, BadHostPlanIsRefusedWithFileAndLine) {
  const std::string out = temp_dir("deploy-badhosts");
  std::ofstream(out + "/hosts.yaml") << "hosts:\n  ground: {address: 10.0.0.1}\n"
                                     << "place: {supervisor: ground, environment: ground, recorder: ground,\n"
                                     << "        satellites: moon}\n";
  CliRun r =
      run_cli({"run", kDefault, "--out", out + "/run", "--hosts", out + "/hosts.yaml"}, out + "/cli.log", 30);
  const std::string text = read_file(out + "/cli.log");
  EXPECT_EQ(r.exit_code, 2) << text;
  EXPECT_NE(text.find("hosts.yaml:4:"), std::string::npos) << text;
  EXPECT_NE(text.find("no host 'moon'"), std::string::npos) << text;
}

void run_across_namespaces(const std::string& name, const std::string& domain, bool lossy) {
  if (!can_make_namespaces()) GTEST_SKIP() << "needs root and ip netns (CI runs as root)";
  NetnsHosts net;
  ASSERT_TRUE(net.ok()) << "could not build the network namespaces";
  if (lossy) {
    const std::string applied = net.add_loss_and_delay();
    ASSERT_FALSE(applied.empty()) << "neither tc netem nor nft could add loss";
    std::cout << "[ netns ] " << applied << "\n";
  }
  const std::string out = temp_dir(name);
  const std::string hosts = net.write_hosts_yaml(out);
  CliRun r = run_cli(
      {"run", kDefault, "--out", out + "/run", "--duration", kDuration, "--domain", domain, "--hosts", hosts},
      out + "/cli.log", 280);
  const std::string log = read_file(out + "/cli.log");
  ASSERT_EQ(r.exit_code, 0) << log;
  EXPECT_NE(log.find("hosts from"), std::string::npos) << log;
  EXPECT_EQ(digest_of(out + "/run"), plain_digest()) << log;
  // The satellites really were in their namespaces: each process binds only its host's address (SHM off),
  // which exists nowhere else — a satellite started outside its namespace fails at once ("no interface").
  CliRun plan = run_cli(
      {"run", kDefault, "--out", out + "/plan", "--domain", domain, "--hosts", hosts, "--print-commands"},
      out + "/plan.txt", 30);
  const std::string commands = read_file(out + "/plan.txt");
  const auto host_b = commands.find("# on host host-b");
  ASSERT_NE(host_b, std::string::npos) << commands;
  EXPECT_NE(commands.find("--interface " + net.address(3), host_b), std::string::npos) << commands;
  EXPECT_NE(commands.find("--id polar", host_b), std::string::npos) << commands;
  std::cout << "[ netns ] " << name << ": " << r.seconds << " s wall for " << kDuration << " steps\n";
}

TEST(Deployment, ThreeNetworkNamespacesThroughADiscoveryServer) {
  run_across_namespaces("deploy-netns", "115", false);
}

TEST(Deployment, ThreeNetworkNamespacesWithLossAndDelay) {
  run_across_namespaces("deploy-lossy", "116", true);
}

}  // namespace
}  // namespace cs::test
