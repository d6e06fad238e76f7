// Multi-process runs: a 3-satellite run agrees bit for bit with the single-process propagation of the same
// models (and with the continuous-environment reference within the coupling error); two runs give identical
// state digests also with random publication delays, another start order and another transport.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "cli_process.h"
#include "scenario/scenario_loader.h"
#include "sim/single_process_run.h"

namespace cs::test {
namespace {

const std::string kDefault = std::string(CS_SOURCE_DIR) + "/scenarios/default.yaml";

nlohmann::json run_ok(const std::string& name, std::vector<std::string> extra) {
  const std::string out = temp_dir(name);
  std::vector<std::string> args{"run", kDefault, "--out", out, "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  CliRun r = run_cli(args, out + "/cli.log", 180);
  EXPECT_EQ(r.exit_code, 0) << read_file(out + "/cli.log");
  EXPECT_TRUE(children_of(r.pid).empty());
  return read_json(out + "/summary.json");
}

TEST(MultiProcessRun, AgreesWithSingleProcessPropagation) {
  const auto summary = run_ok("agree", {"--duration", "1200", "--domain", "61"});
  ScenarioOverrides ov;
  ov.duration_s = 1200;
  const Scenario sc = load_scenario(kDefault, ov);
  ASSERT_EQ(summary["final_states"].size(), sc.satellites.size());
  EXPECT_EQ(summary["steps"].get<int>(), 1200);

  // Same models, same lock-step coupling, one process: bit-identical history.
  const auto lock = run_single_process(sc, CouplingMode::kLockStep);
  EXPECT_EQ(summary["state_digest"].get<std::string>(), lock.state_digest);

  // Against the environment evaluated continuously: the documented coupling error (docs/architecture.md
  // "Coupling").
  const auto cont = run_single_process(sc, CouplingMode::kContinuous);
  for (const auto& f : summary["final_states"]) {
    const auto& r = f["r_eci_m"];
    const Vec3 r_dist(r[0].get<double>(), r[1].get<double>(), r[2].get<double>());
    const double err = (r_dist - cont.final_eci.at(f["id"].get<std::string>()).r_m).norm();
    std::printf("%s: coupling error after 1200 s = %.3e m\n", f["id"].get<std::string>().c_str(), err);
    EXPECT_LT(err, 1e-3) << f["id"];
  }
}

TEST(MultiProcessRun, DeterministicUnderJitterStartOrderAndTransport) {
  const auto a = run_ok("det-a", {"--duration", "600", "--domain", "62"});
  const auto b = run_ok("det-b", {"--duration", "600", "--domain", "63", "--debug-publish-jitter-us", "300",
                                  "--start-order", "satellites-first"});
  const auto c = run_ok("det-c", {"--duration", "600", "--domain", "64", "--transport", "udp-localhost"});
  ASSERT_FALSE(a["state_digest"].get<std::string>().empty());
  EXPECT_EQ(a["state_digest"], b["state_digest"]);
  EXPECT_EQ(a["state_digest"], c["state_digest"]);
}

TEST(MultiProcessRun, PacedRunKeepsToRealTimeFactor) {
  const auto s = run_ok("paced", {"--duration", "200", "--domain", "65", "--realtime", "100"});
  const double speed = s["sim_seconds_per_wall_second"].get<double>();
  EXPECT_GT(speed, 80);
  EXPECT_LT(speed, 110);
}

// The environment's window (run.environment_window_steps) changes what a satellite with magnetometers and
// magnetorquers is sent in the last bits: every window — one sample per step, the default, and one that does
// not divide the run — gives the digest of the single-process reference sampling the same way.
TEST(MultiProcessRun, EveryEnvironmentWindowAgreesWithTheReference) {
  std::ifstream in(std::string(CS_SOURCE_DIR) + "/scenarios/wheels-survey-600km.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::map<int, std::string> digests;
  for (int w : {1, 7, 10}) {
    std::string yaml = text.str();
    const auto at = yaml.find("\nrun:\n");
    ASSERT_NE(at, std::string::npos);
    yaml.insert(at + 6, "  environment_window_steps: " + std::to_string(w) + "\n");
    const std::string dir = temp_dir("window-" + std::to_string(w));
    const std::string file = dir + "/survey.yaml";
    std::ofstream(file) << yaml;
    CliRun r = run_cli({"run", file, "--out", dir + "/run", "--quiet", "--duration", "300", "--domain",
                        std::to_string(140 + w)},
                       dir + "/cli.log", 180);
    ASSERT_EQ(r.exit_code, 0) << read_file(dir + "/cli.log");
    const auto summary = read_json(dir + "/run/summary.json");
    ScenarioOverrides ov;
    ov.duration_s = 300;
    const Scenario sc = load_scenario(file, ov);
    ASSERT_EQ(sc.run.environment_window_steps, w);
    EXPECT_EQ(summary["state_digest"].get<std::string>(),
              run_single_process(sc, CouplingMode::kLockStep).state_digest)
        << "window " << w;
    digests[w] = summary["state_digest"].get<std::string>();
  }
  EXPECT_NE(digests[1], digests[10]);  // the window really is used
}

}  // namespace
}  // namespace cs::test
