// deployment_bench: what deployment choices cost, and the soak (issue 7; a measurement, not a ctest test;
// docs/benchmark.md "Deployment").
//
//   deployment_bench [--satellites N] [--duration S]
//       the same scenario over shm (the baseline, in the same run), local, discovery-server, and DDS Security
//       (--secure): sim s / wall s, ratio to the baseline, start-up, and the digest (must be equal)
//   deployment_bench --restart [--satellites 8] [--duration 20000]
//       --restart-on-failure: the journals' cost on a run without faults, and a run with one satellite killed
//       (-9) at 40 % of the run: extra wall time, the restart's replay, and the digest (must be equal)
//   deployment_bench --soak [--satellites 64] [--duration 86400] [--step 1]
//       one long recorded run: speed, the resident memory of the run's processes early and late (growth;
//       every sample in <work-dir>/soak-rss.csv), and the recorder's exact count of satellite states against
//       N · (steps + 1)
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_scenario.h"

namespace {

using Clock = std::chrono::steady_clock;

struct RunResult {
  bool ok = false;
  double speed = 0;      // sim s / wall s (stepping)
  double startup_s = 0;  // until the first grant
  std::string digest;
  std::string dir;
};

std::string read_file(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string write_scenario(const std::string& dir, int n, double duration_s, int domain, double step_s = 1) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  cs::bench::BenchScenarioParams p;
  p.satellites = n;
  p.duration_s = duration_s;
  p.step_s = step_s;
  p.domain_id = domain;
  p.recording = true;
  std::ofstream(dir + "/scenario.yaml") << cs::bench::bench_scenario_yaml(p);
  return dir + "/scenario.yaml";
}

RunResult read_result(const std::string& out) {
  RunResult r;
  r.dir = out;
  std::ifstream f(out + "/summary.json");
  if (!f) return r;
  const auto j = nlohmann::json::parse(f);
  r.ok = j.value("status", "") == "completed";
  r.speed = j.value("sim_seconds_per_wall_second", 0.0);
  r.startup_s = j.value("startup_wall_seconds", 0.0);
  r.digest = j.value("state_digest", "");
  return r;
}

RunResult run_with(const std::string& scenario, const std::string& out, const std::string& extra) {
  const std::string cmd = std::string(CS_BIN_DIR) + "/constellation run " + scenario + " --out " + out +
                          " --quiet " + extra + " > " + out + ".log 2>&1";
  std::filesystem::remove_all(out);
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "deployment_bench: run failed: " << cmd << "\n" << read_file(out + ".log");
    return {};
  }
  return read_result(out);
}

int compare_transports(int n, double duration_s, const std::string& work) {
  const std::string scenario = write_scenario(work, n, duration_s, 150);
  struct Variant {
    const char* name;
    std::string args;
  };
  const std::vector<Variant> variants{{"shm (baseline)", "--transport shm --domain 150"},
                                      {"local", "--transport local --domain 151"},
                                      {"discovery-server", "--transport discovery-server --domain 152"},
                                      {"secure (local + DDS Security)", "--secure --domain 153"}};
  std::cout
      << "deployment_bench: " << n << " satellites, " << duration_s
      << " s simulated, dt = 1 s, recorder on; best of 2 runs each\n\n"
      << "| transport | sim s / wall s | ratio to shm | start-up | digest |\n|---|---:|---:|---:|---|\n";
  double baseline = 0;
  std::string digest0;
  int bad = 0;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    RunResult best;
    for (int rep = 0; rep < 2; ++rep) {
      RunResult r =
          run_with(scenario, work + "/run" + std::to_string(i) + "-" + std::to_string(rep), variants[i].args);
      if (r.ok && r.speed > best.speed) best = r;
    }
    if (!best.ok) {
      std::cout << "| " << variants[i].name << " | failed | | | |\n";
      ++bad;
      continue;
    }
    if (i == 0) {
      baseline = best.speed;
      digest0 = best.digest;
    }
    const bool same = best.digest == digest0;
    bad += same ? 0 : 1;
    std::printf("| %s | %.0fx | %.2f | %.2f s | %s |\n", variants[i].name, best.speed,
                baseline > 0 ? best.speed / baseline : 0.0, best.startup_s,
                same ? "= baseline" : ("DIFFERENT " + best.digest.substr(0, 12)).c_str());
  }
  std::cout << "\ncost of DDS Security = shm speed / secure speed (in the table: 1 / ratio)\n";
  return bad == 0 ? 0 : 1;
}

// Resident memory (VmRSS, KiB) of the descendants of `root`, by process name.
// The launcher started in the background (stdout and stderr to <out>.log).
pid_t start_run(const std::string& scenario, const std::string& out, const std::vector<std::string>& extra) {
  std::filesystem::remove_all(out);
  std::cout.flush();  // the child must not print the parent's buffered output again
  std::fflush(stdout);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string exe = std::string(CS_BIN_DIR) + "/constellation";
    const std::string log = out + ".log";
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    std::vector<std::string> args{exe, "run", scenario, "--out", out, "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

// The satellite process of a run with this id (a child of the launcher), or -1.
pid_t satellite_of(pid_t launcher, const std::string& id) {
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string d = e.path().filename().string();
    if (d.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream st(e.path() / "stat");
    std::string line;
    if (!std::getline(st, line) || line.rfind(')') == std::string::npos) continue;
    std::istringstream rest(line.substr(line.rfind(')') + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid != launcher) continue;
    std::ifstream cmd(e.path() / "cmdline");
    const std::string argv((std::istreambuf_iterator<char>(cmd)), std::istreambuf_iterator<char>());
    if (argv.find(std::string("--id") + '\0' + id + '\0') != std::string::npos) return std::stoi(d);
  }
  return -1;
}

int restart_cost(int n, double duration_s, const std::string& work) {
  const std::string scenario = write_scenario(work, n, duration_s, 155);
  std::cout << "deployment_bench --restart: " << n << " satellites, " << duration_s
            << " s simulated, dt = 1 s, recorder on, batch; a run with restarts is on transport local\n\n";
  const RunResult plain = run_with(scenario, work + "/plain", "--domain 155");
  const RunResult local = run_with(scenario, work + "/local", "--domain 155 --transport local");
  const RunResult journaled = run_with(scenario, work + "/journaled", "--domain 155 --restart-on-failure");
  if (!plain.ok || !local.ok || !journaled.ok) return 1;
  const double plain_wall = duration_s / plain.speed;
  // The killed run: sat-003 dies at 40 % of the plain run's wall time.
  const std::string out = work + "/killed";
  const auto t0 = Clock::now();
  const pid_t pid = start_run(scenario, out, {"--domain", "155", "--restart-on-failure"});
  std::this_thread::sleep_for(std::chrono::duration<double>(plain.startup_s + 0.4 * plain_wall));
  const pid_t victim = satellite_of(pid, "sat-003");
  if (victim > 0) ::kill(victim, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const double killed_wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const RunResult killed = read_result(out);
  const std::string log = read_file(out + "/logs/satellite-sat-003~1.log");
  std::smatch m;
  const bool replayed = std::regex_search(log, m, std::regex(R"(replayed (\d+) steps in ([0-9.e-]+) s)"));
  std::printf("| run | sim s / wall s | ratio to plain | digest |\n|---|---:|---:|---|\n");
  std::printf("| plain, shm (baseline) | %.0fx | 1.00 | %s |\n", plain.speed,
              plain.digest.substr(0, 12).c_str());
  std::printf("| plain, local | %.0fx | %.2f | %s |\n", local.speed, local.speed / plain.speed,
              local.digest == plain.digest ? "= plain" : "DIFFERENT");
  std::printf("| --restart-on-failure, no fault (journals) | %.0fx | %.2f | %s |\n", journaled.speed,
              journaled.speed / plain.speed, journaled.digest == plain.digest ? "= plain" : "DIFFERENT");
  if (!killed.ok || victim <= 0) {
    std::cout << "| sat-003 killed at 40 % | failed (victim " << victim << ") | | |\n"
              << read_file(out + ".log");
    return 1;
  }
  std::printf("| sat-003 killed at 40 %% | %.0fx | %.2f | %s |\n", killed.speed, killed.speed / plain.speed,
              killed.digest == plain.digest ? "= plain" : "DIFFERENT");
  std::printf(
      "\nkilled run: %.2f s wall against %.2f s (journaled, no fault): a restart costs %.2f s (run-to-run "
      "noise is about +-1 s)",
      killed_wall, duration_s / journaled.speed + journaled.startup_s,
      killed_wall - duration_s / journaled.speed - journaled.startup_s);
  if (replayed) std::printf(", of which replaying %s steps %s s", m[1].str().c_str(), m[2].str().c_str());
  std::uintmax_t journal_bytes = 0;
  for (const auto& e : std::filesystem::directory_iterator(work + "/journaled/checkpoints"))
    journal_bytes += std::filesystem::file_size(e.path());
  std::printf("\njournals: %.1f MB for %d satellites (%.0f bytes per satellite-step)\n", journal_bytes / 1e6,
              n, static_cast<double>(journal_bytes) / n / (duration_s + 1));
  std::printf("journal cost = journaled speed / local speed = %.2f\n", journaled.speed / local.speed);
  return killed.digest == plain.digest && journaled.digest == plain.digest ? 0 : 1;
}

std::map<std::string, long> rss_of_descendants(pid_t root) {
  std::map<pid_t, pid_t> parent;
  std::map<pid_t, std::string> name;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string d = e.path().filename().string();
    if (d.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream st(e.path() / "stat");
    std::string line;
    if (!std::getline(st, line)) continue;
    const auto open = line.find('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    parent[std::stoi(d)] = ppid;
    name[std::stoi(d)] = line.substr(open + 1, close - open - 1);
  }
  std::map<std::string, long> out;
  for (const auto& [pid, pp] : parent) {
    pid_t p = pid;
    while (p > 1 && p != root) p = parent.count(p) ? parent[p] : 0;
    if (p != root || pid == root) continue;
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    std::string l;
    while (std::getline(status, l)) {
      if (l.rfind("VmRSS:", 0) == 0) out[name[pid]] += std::stol(l.substr(6));
    }
  }
  return out;
}

int soak(int n, double duration_s, double step_s, const std::string& work) {
  const std::string scenario = write_scenario(work, n, duration_s, 154, step_s);
  const std::string out = work + "/soak";
  const auto steps = static_cast<long long>(std::llround(duration_s / step_s));
  std::cout << "deployment_bench --soak: " << n << " satellites, " << duration_s
            << " s simulated (dt = " << step_s << " s, " << steps << " steps), recorder on, shm\n";
  const pid_t pid = start_run(scenario, out, {"--domain", "154"});
  const auto t0 = Clock::now();
  std::vector<std::pair<double, std::map<std::string, long>>> samples;
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    std::this_thread::sleep_for(std::chrono::seconds(5));
    auto rss = rss_of_descendants(pid);
    if (!rss.empty()) samples.emplace_back(std::chrono::duration<double>(Clock::now() - t0).count(), rss);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  {
    std::ofstream csv(work + "/soak-rss.csv");
    csv << "wall_s,process,rss_mb\n";
    for (const auto& [t, rss] : samples) {
      for (const auto& [name, kib] : rss) csv << t << "," << name << "," << kib / 1024.0 << "\n";
    }
  }
  const RunResult r = read_result(out);
  if (!r.ok || samples.size() < 4) {
    std::cerr << "deployment_bench: soak run failed\n" << read_file(out + ".log");
    return 1;
  }
  // Early: the first sample after two fifths of the stepping (start-up behind — at 64 satellites it is 40 %
  // of a 2-hour run's wall time —, and the writers' histories, 1000 steps deep, full when the run has 2500
  // steps or more); late: the last full sample (before processes leave).
  const double early_s = r.startup_s + 0.4 * std::max(0.0, samples.back().first - r.startup_s);
  std::size_t first = 0;
  while (first + 1 < samples.size() && samples[first].first < early_s) ++first;
  const auto& early = samples[first];
  std::size_t last = samples.size() - 1;
  while (last > 0 && samples[last].second.size() < early.second.size()) --last;
  const auto& late = samples[last];
  std::printf("speed %.1fx real time (%.0f s wall), start-up %.2f s, digest %s\n", r.speed, wall, r.startup_s,
              r.digest.substr(0, 16).c_str());
  std::printf("| process | RSS at %.0f s | RSS at %.0f s | growth |\n|---|---:|---:|---:|\n", early.first,
              late.first);
  for (const auto& [name, kib] : early.second) {
    const long after = late.second.count(name) ? late.second.at(name) : 0;
    std::printf("| %s (all) | %.1f MB | %.1f MB | %+.1f MB (%+.1f %%) |\n", name.c_str(), kib / 1024.0,
                after / 1024.0, (after - kib) / 1024.0, kib > 0 ? 100.0 * (after - kib) / kib : 0.0);
  }
  // The recorder's own count of satellite states against what the run must have produced.
  const std::string rec = read_file(out + "/logs/recorder.log");
  std::smatch m;
  const auto expected = static_cast<long long>(n) * (steps + 1);
  long long recorded = -1;
  if (std::regex_search(rec, m, std::regex(R"(cs/satellite_state: (\d+))")))
    recorded = std::stoll(m[1].str());
  std::printf("satellite states recorded: %lld of %lld expected (%s)\n", recorded, expected,
              recorded == expected ? "exact" : "MISMATCH");
  return recorded == expected ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"deployment_bench: transports and DDS Security against shm; --soak: a long recorded run"};
  int n = 0;
  double duration = 0, step_s = 1;
  bool soak_mode = false, restart_mode = false;
  std::string work = "/tmp/cs-deployment-bench";
  app.add_option("--satellites", n, "satellites (default 8; 64 with --soak)");
  app.add_option("--duration", duration, "simulated seconds (default 3000; 86400 with --soak)");
  app.add_flag("--soak", soak_mode, "one long recorded run: memory growth and exact sample counts");
  app.add_option("--step", step_s, "--soak: the scenario's step_s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_flag("--restart", restart_mode,
               "--restart-on-failure: journal cost, and a satellite killed and restarted");
  app.add_option("--work-dir", work, "where the runs go")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (restart_mode) return restart_cost(n > 0 ? n : 8, duration > 0 ? duration : 20000, work);
  if (soak_mode) return soak(n > 0 ? n : 64, duration > 0 ? duration : 86400, step_s, work);
  return compare_transports(n > 0 ? n : 8, duration > 0 ? duration : 3000, work);
}
