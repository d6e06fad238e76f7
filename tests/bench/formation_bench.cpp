// formation_bench: the cost of formation control in a distributed run (docs/benchmark.md "Formation cost").
// A measurement, not a ctest test. For the pair of [AERO] §3.2 and the 1 + 4 formation it runs
// `constellation run` (no recorder, 2 runs each, best kept) with the formation and, as the baseline in the
// same program, the same satellites with the `formation:` block removed (fixed attitudes, no relative states
// or commands on the wire); each run's state digest against the same scenario run in one process
// (run_single_process); then the controller's own cost per controller step in one process.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "scenario/scenario_loader.h"
#include "sim/formation_setup.h"
#include "sim/single_process_run.h"

namespace {

using Clock = std::chrono::steady_clock;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The scenario text with recording off, and without its formation block when `formation` is false.
std::string variant(const std::string& text, bool formation) {
  std::string t = text;
  if (!formation) {
    const auto at = t.find("\nformation:");
    if (at != std::string::npos) t = t.substr(0, at + 1);
  }
  return t + "\nrecording:\n  enabled: false\n";
}

struct RunResult {
  double speed = 0;           // sim s per wall s
  bool digest_match = false;  // summary.json's state_digest = the single-process reference's
};

RunResult run(const std::string& name, const std::string& text, double duration_s, int domain) {
  const std::string dir = "/tmp/formation_bench-" + name;
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  std::ofstream(dir + "/scenario.yaml") << text;
  char dur[32];
  std::snprintf(dur, sizeof dur, "%.0f", duration_s);
  const std::string cmd = std::string(CS_BIN_DIR) + "/constellation run " + dir + "/scenario.yaml --out " +
                          dir + "/out --quiet --duration " + dur + " --domain " + std::to_string(domain) +
                          " > " + dir + "/run.log 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "formation_bench: run failed, see " << dir << "/run.log" << std::endl;
    return {};
  }
  std::ifstream in(dir + "/out/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  cs::Scenario sc = cs::load_scenario(dir + "/scenario.yaml");
  sc.duration_s = duration_s;
  const std::string reference = cs::run_single_process(sc, cs::CouplingMode::kLockStep).state_digest;
  return {j["sim_seconds_per_wall_second"].get<double>(), j.value("state_digest", "") == reference};
}

int compare(const std::string& scenario, double duration_s, int domain) {
  const std::string text = read(std::string(CS_SOURCE_DIR) + "/scenarios/" + scenario + ".yaml");
  double with = 0, without = 0;
  bool match = true;
  for (int trial = 0; trial < 2; ++trial) {
    const RunResult a = run(scenario + "-fixed", variant(text, false), duration_s, domain);
    const RunResult b = run(scenario + "-formation", variant(text, true), duration_s, domain + 1);
    without = std::max(without, a.speed);
    with = std::max(with, b.speed);
    match = match && a.digest_match && b.digest_match;
  }
  if (with <= 0 || without <= 0) return 1;
  std::printf("%s, %.0f simulated s as processes, no recorder (2 runs each, best kept):\n", scenario.c_str(),
              duration_s);
  std::printf("  fixed attitudes, no formation : %8.0fx real time\n", without);
  std::printf("  formation control             : %8.0fx real time  (x%.2f slower)\n", with, without / with);
  std::printf("  state digests of all 4 runs vs the single-process reference: %s\n",
              match ? "MATCH" : "MISMATCH");
  return match ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  double duration = 5472;  // one orbit at 340 km
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--duration") duration = std::atof(argv[++i]);
  int rc = compare("formation-linear-340km", duration, 100);
  rc |= compare("formation-4-deputies-340km", duration, 102);

  // The controller alone: one FormationCommander step (4 deputies: 4 LQR feedbacks + allocations).
  for (const char* name : {"formation-linear-340km", "formation-4-deputies-340km"}) {
    const cs::Scenario sc = cs::load_scenario(std::string(CS_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
    const cs::FormationCommander cmd = cs::make_formation_commander(sc);
    std::vector<cs::RelativeState> x(sc.formation->deputies.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i].r_lvlh_m = cs::Vec3(10.0 * i, 5, 150);
    const int n = 20000;
    double sink = 0;
    const auto t0 = Clock::now();
    for (int k = 0; k < n; ++k) sink += cmd.command(10.0 * k, x).commands.back().theta_rad;
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / n;
    std::printf("%s: controller step (all deputies) %.1f us (%.3g)\n", name, us, sink > 0 ? 1.0 : 0.0);
  }
  return rc;
}
