// Start-up waits sleep: a satellite and the environment waiting to be matched with the rest of a run use
// (almost) no CPU. A matched status left unread keeps its WaitSet condition triggered, and the wait then
// spins — once every process of a 64-satellite start-up did, which doubled it (docs/benchmark.md "Start-up").
#include <signal.h>

#include <chrono>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "cli_process.h"

namespace cs::test {
namespace {

const std::string kScenario = std::string(CS_SOURCE_DIR) + "/scenarios/default.yaml";

// Waits (at most deadline_s) until the file holds text; test harness polling of a log file.
bool wait_for_text(const std::string& path, const std::string& text, double deadline_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(deadline_s);
  while (std::chrono::steady_clock::now() < end) {
    if (read_file(path).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

TEST(Startup, ProcessesWaitingToBeMatchedSleep) {
  const std::string out = temp_dir("startup-wait");
  // The environment and one satellite of three, no supervisor and no recorder: both match each other (the
  // satellite holds the environment's model, the environment's writer of that satellite's samples is
  // matched) and then wait for the rest of the run, which never comes, until their readiness deadline.
  const std::vector<std::string> common{"--scenario", kScenario, "--run-id",    "startup-wait",
                                        "--domain",   "127",     "--transport", "shm"};
  CliRun env = start_program("environment", common, out + "/environment.log");
  CliStopper env_stop{env};
  std::vector<std::string> sat_args = common;
  sat_args.insert(sat_args.end(), {"--id", "chief"});
  CliRun sat = start_program("satellite", sat_args, out + "/satellite.log");
  CliStopper sat_stop{sat};
  // The satellite reports what it waits for every 10 s; this line says the two are matched.
  ASSERT_TRUE(wait_for_text(out + "/satellite.log", "environment model held", 90))
      << read_file(out + "/satellite.log");

  const double sat0 = cpu_seconds(sat.pid), env0 = cpu_seconds(env.pid);
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the window over which CPU is counted
  const double sat1 = cpu_seconds(sat.pid), env1 = cpu_seconds(env.pid);
  const double window_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_GE(sat0, 0);
  ASSERT_GE(env0, 0);
  ASSERT_GE(sat1, 0) << "the satellite left early:\n" << read_file(out + "/satellite.log");
  ASSERT_GE(env1, 0) << "the environment left early:\n" << read_file(out + "/environment.log");
  // A spinning wait takes a core, or its share of a loaded machine's two: well above a tenth of the window.
  // A sleeping one wakes for its wait slices and Fast DDS's announcements only (milliseconds).
  EXPECT_LT(sat1 - sat0, 0.1 * window_s) << "the satellite's start-up wait spins";
  EXPECT_LT(env1 - env0, 0.1 * window_s) << "the environment's start-up wait spins";

  kill(sat.pid, SIGTERM);
  kill(env.pid, SIGTERM);
  wait_cli(sat, 30);
  wait_cli(env, 30);
}

}  // namespace
}  // namespace cs::test
