// constellation_bench: speed, start-up, step times, memory and CPU of `constellation run`, against targets.
// It compares each run with a single-process propagation of the same models, with a Fast DDS round trip and
// with the same run without the recorder, all measured in the same invocation (docs/benchmark.md).
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_scenario.h"
#include "bench_stats.h"
#include "dds/transport_counts_file.h"
#include "process/child_process.h"
#include "process_monitor.h"
#include "round_trip.h"
#include "scenario/scenario_loader.h"
#include "sim/single_process_run.h"
#include "step_probe.h"

namespace cs::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

// NASA 42, single process, the reference figures of the targets (simulated seconds per wall second).
const std::map<int, double> kNasa42{{1, 7100}, {2, 5300}, {10, 1460}, {50, 306}};
// The same single-process simulator with the full models (--full-models: GOST, IGRF 10, wheels,
// magnetorquers, ADCS at 10 Hz), end to end, as measured on this machine (issue 16).
const std::map<int, double> kNasa42FullModels{{2, 5393}, {10, 1548}, {50, 335}};

struct Options {
  std::vector<int> sizes{1, 4, 16, 50};
  double duration_s = 5700;
  int domain_base = 40;
  std::string json_path;
  std::string work_dir;
  std::string bin_dir = CS_BIN_DIR;
  bool keep = false;
  int rtt_warmup = 100;
  int rtt_count = 1000;
  double run_timeout_s = 600;
  double sample_hz = 20;
  bool pong = false;
  int rtt_domain = 0;
  bool no_step_probe = false;
  bool no_recording_comparison = false;
  bool full_models = false;
  int environment_window_steps = 0;
  bool probe = false;
  ProbeOptions probe_opts;
};

// The `recording` block of summary.json (docs/recording.md), read back from the MCAP file by the launcher.
struct RecordingFigures {
  bool present = false;  // summary.json has the block
  std::string file;
  std::uint64_t bytes = 0, messages = 0, chunks = 0;
  std::map<std::string, std::uint64_t> messages_per_topic;
  bool complete = false;
};

// The DDS messages the processes of one kind handled (their transport counts files, summed), and their CPU.
struct HandledByKind {
  int processes = 0;
  std::array<double, dds::kSummaryFields> counts{};  // dds::SummaryField order
  double cpu_s = 0;                                  // sampled per role (ProcessMonitor)
};

// The transport counts of one run: the whole run (start-up and shutdown included) and, from the counts'
// series, the stepping alone.
struct HandledMessages {
  std::string dir;  // CS_TRANSPORT_COUNTS_DIR of the run
  int files = 0;
  std::map<std::string, HandledByKind> whole;  // by process kind
  // Stepping: between the first and the last step every satellite's state reached the probe (source
  // timestamps), else the launch + start-up to the last step; its steps, by process kind.
  bool stepping_ok = false;
  std::string stepping_from;  // "probe" or "launch + start-up"
  double stepping_s = 0;
  std::uint64_t stepping_steps = 0;
  std::map<std::string, HandledByKind> stepping;
};

// One `constellation run`, as measured by run_distributed.
struct DistributedRun {
  int domain = 0;
  bool recording = true;  // the scenario starts a recorder
  bool ok = false;
  std::string error;           // the run failed (no figures)
  std::string shutdown_error;  // every step completed, but the launcher reported a failure afterwards
  std::string run_dir;
  // From summary.json.
  std::uint64_t steps = 0;
  double wall_s = 0, startup_s = 0, speed = 0;
  std::string digest;
  long rhs = 0;
  // Measured here.
  double launcher_wall_s = 0;  // fork of the launcher to its exit (start-up, run, shutdown)
  double cpu_s = 0;            // launcher + every process it reaped (wait4)
  std::map<std::string, RoleSummary> roles;
  long monitor_samples = 0;
  StepTimes probe;
  double step_mean_us = 0, probe_mean_us = 0, step_p50_us = 0, step_p99_us = 0, step_max_us = 0,
         arrival_p99_us = 0;
  // CPU per role sampled up to the last step (start-up + stepping after the launch; shutdown excluded).
  std::map<std::string, double> cpu_to_last_step;
  double cpu_to_last_step_all = 0;  // sum over the roles
  RecordingFigures rec;
  std::string recording_error;  // recording enabled, but summary.json has no complete recording (an error)
  HandledMessages handled;
};

// One N: the distributed run as a user gets it (with the recorder), the single process, and the same
// distributed run without the recorder (the baseline of the recording's cost).
struct SizeResult : DistributedRun {
  int n = 0;
  bool extra = false;  // run only for the round-trip comparison (N = 2 not asked for)
  // Single process.
  double single_wall_s = 0, single_speed = 0, single_step_us = 0;
  std::string single_digest;
  long single_rhs = 0;
  bool digest_match = false;
  double overhead = 0;
  // Without the recorder (absent with --no-recording-comparison).
  std::optional<DistributedRun> norec;
  bool norec_digest_match = false;
  double recording_overhead = 0;  // speed without the recorder / speed with it
};

int process_count(int n, bool recording) { return n + 2 + (recording ? 1 : 0); }

double mb(long kib) { return static_cast<double>(kib) * 1024.0 / 1e6; }

std::string fmt(double v, int prec) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

std::string self_exe() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("/proc/self/exe") : p.string();
}

std::string hex(long v) {
  std::ostringstream s;
  s << std::hex << v;
  return s.str();
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::string make_work_dir(const Options& o) {
  if (!o.work_dir.empty()) {
    fs::create_directories(o.work_dir);
    return fs::canonical(o.work_dir).string();
  }
  std::string tmpl = (fs::temp_directory_path() / "constellation_bench-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("cannot create a temporary folder");
  return tmpl;
}

// Warns when the domain's shared-memory discovery port already exists: another run uses the domain, or a run
// that crashed left it behind. A stale one can stop all discovery on the domain (docs/benchmark.md).
void warn_stale_discovery_port(int domain) {
  const std::string port = std::to_string(7400 + 250 * domain);  // Fast DDS's PB + DG * domain
  const std::string path = "/dev/shm/fastrtps_port" + port;
  std::error_code ec;
  if (!fs::exists(path, ec)) return;
  std::cout
      << "\n  warning: " << path << " exists before the run on domain " << domain
      << ": another run uses this domain, or a crashed run left it. If the start-up hangs, remove it and "
         "/dev/shm/sem.fastrtps_port"
      << port << "_mutex while nothing runs on the domain, or choose another --domain-base.\n ";
}

// The process kind of an executable of a run, as the process monitor names its roles.
std::string process_kind(const std::string& executable) {
  return executable == "constellation" ? "launcher" : executable;
}

// The launcher's environment: this process's, with CS_TRANSPORT_COUNTS_DIR=DIR (the launcher's children
// inherit it: child_process.cpp execvp).
std::vector<std::string> launcher_environment(const std::string& dir) {
  const std::string key = std::string(dds::kTransportCountsDirVariable) + "=";
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, key.c_str(), key.size()) != 0) env.emplace_back(*e);
  }
  env.push_back(key + dir);
  return env;
}

// The probe's first and last step that every satellite's state reached (system clock, the source
// timestamps), from the records it wrote (step_probe.cpp).
bool probe_step_window(const std::string& path, int satellites, std::int64_t& from_ns, std::int64_t& to_ns,
                       std::uint64_t& steps) {
  std::ifstream in(path);
  std::string w1, w2, w3;
  std::uint64_t samples = 0, n = 0;
  int matched = 0;
  in >> w1 >> samples >> w2 >> matched >> w3 >> n;
  if (!in || w1 != "samples") return false;
  std::optional<std::uint64_t> first, last;
  for (std::uint64_t k = 0; k < n; ++k) {
    std::uint32_t count = 0;
    std::int64_t source_ns = 0, arrival_ns = 0;
    if (!(in >> count >> source_ns >> arrival_ns)) return false;
    if (count != static_cast<std::uint32_t>(satellites)) continue;
    if (!first) {
      first = k;
      from_ns = source_ns;
    }
    last = k;
    to_ns = source_ns;
  }
  if (!first || *last <= *first || to_ns <= from_ns) return false;
  steps = *last - *first;
  return true;
}

// Reads the run's transport counts files: the whole run by kind and, between FROM and TO (system clock
// ns), the stepping; CPU per kind from the monitor (ROLES: whole run; CPU_FROM, CPU_TO: the window's ends).
void read_handled(HandledMessages& h, const std::map<std::string, RoleSummary>& roles,
                  const std::map<std::string, double>& cpu_from, const std::map<std::string, double>& cpu_to,
                  std::int64_t from_ns, std::int64_t to_ns) {
  const auto processes = dds::read_transport_counts(h.dir);
  h.files = static_cast<int>(processes.size());
  for (const auto& p : processes) {
    const std::string kind = process_kind(p.executable);
    HandledByKind& w = h.whole[kind];
    HandledByKind& s = h.stepping[kind];
    ++w.processes;
    ++s.processes;
    const dds::CountsSummary total = dds::summary_of(p.total);
    const dds::CountsSummary a = p.at(from_ns), b = p.at(to_ns);
    for (std::size_t f = 0; f < dds::kSummaryFields; ++f) {
      w.counts[f] += static_cast<double>(total[f]);
      s.counts[f] += static_cast<double>(b[f]) - static_cast<double>(a[f]);
    }
  }
  auto cpu = [](const std::map<std::string, double>& m, const std::string& kind) {
    const auto it = m.find(kind);
    return it == m.end() ? 0.0 : it->second;
  };
  for (auto& [kind, w] : h.whole) {
    const auto it = roles.find(kind);
    w.cpu_s = it == roles.end() ? 0.0 : it->second.cpu_s;
    h.stepping[kind].cpu_s = cpu(cpu_to, kind) - cpu(cpu_from, kind);
  }
}

// Starts `constellation run` held at a pipe until the probe and the monitor are in place, measures it, and
// reads its summary. The launcher's run id begins with its pid in hex, hence the probe's partition "cs.<hex
// pid>-*".
void run_distributed(const Options& o, const std::string& yaml_path, const Scenario& sc, DistributedRun& r) {
  const std::string exe = o.bin_dir + "/constellation";
  std::vector<std::string> args{exe,
                                "run",
                                yaml_path,
                                "--out",
                                r.run_dir,
                                "--duration",
                                fmt(o.duration_s, 6),
                                "--domain",
                                std::to_string(r.domain),
                                "--quiet"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Every process of the run counts the DDS messages it handles into a folder of its own (a fresh one).
  r.handled.dir = r.run_dir + "/transport-counts";
  std::error_code counts_ec;
  fs::remove_all(r.handled.dir, counts_ec);
  fs::create_directories(r.handled.dir);
  std::vector<std::string> env = launcher_environment(r.handled.dir);
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string log = r.run_dir + ".launcher.log";
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) throw std::runtime_error("cannot open " + log);
  int go[2];
  if (::pipe2(go, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");

  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec.
    ::close(go[1]);
    char c = 0;
    if (::read(go[0], &c, 1) != 1) _exit(126);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    ::execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  ::close(go[0]);
  ::close(log_fd);

  std::optional<ProbeProcess> probe;
  if (!o.no_step_probe) {
    ProbeOptions po;
    po.domain_id = r.domain;
    po.partition = "cs." + hex(pid) + "-*";
    po.satellites = static_cast<int>(sc.satellites.size());
    po.steps = sc.steps();
    po.out_path = r.run_dir + ".probe.txt";
    try {
      probe.emplace(self_exe(), po);
    } catch (const std::exception& e) {
      // The run is measured without step percentiles.
      r.probe.error = e.what();
    }
  }
  ProcessMonitor monitor(pid, o.sample_hz);
  const auto t0 = Clock::now();
  const auto t0_system = std::chrono::system_clock::now();
  const char c = 'g';
  if (::write(go[1], &c, 1) != 1) throw std::runtime_error("cannot start the launcher");
  ::close(go[1]);

  int status = 0;
  rusage ru{};
  bool timed_out = false;
  for (;;) {
    const pid_t w = ::wait4(pid, &status, WNOHANG, &ru);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) throw std::runtime_error("wait4 failed");
    if (!timed_out && Clock::now() - t0 > std::chrono::duration<double>(o.run_timeout_s)) {
      timed_out = true;
      ::kill(pid, SIGTERM);  // the launcher stops every process of the run
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.launcher_wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  monitor.stop();
  r.roles = monitor.summary();
  r.monitor_samples = monitor.samples_taken();
  r.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  if (probe) {
    r.probe = probe->finish();
    probe.reset();
  } else if (r.probe.error.empty()) {
    r.probe.error = "--no-step-probe";
  }

  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::string failure;
  if (timed_out || code != 0) {
    std::ostringstream e;
    e << "constellation run " << (timed_out ? "timed out and was stopped" : "failed") << " (exit code "
      << code << "); launcher output " << log << ":\n"
      << tail_lines(log, 12) << "    logs of the processes: " << r.run_dir << "/logs";
    failure = e.str();
  }
  std::ifstream in(r.run_dir + "/summary.json");
  if (!in) {
    r.error = failure.empty() ? "no summary.json in " + r.run_dir : failure;
    return;
  }
  const json j = json::parse(in);
  if (!failure.empty()) {
    // A run whose steps all completed (the supervisor wrote a complete summary) and that failed only when the
    // processes left: its figures are kept, and the failure is reported as an error.
    if (j.value("status", "") != "completed" || j.value("state_digest", "").empty()) {
      r.error = failure;
      return;
    }
    r.shutdown_error = failure;
  }
  r.steps = j.at("steps").get<std::uint64_t>();
  r.wall_s = j.at("wall_seconds").get<double>();
  r.startup_s = j.at("startup_wall_seconds").get<double>();
  r.speed = j.at("sim_seconds_per_wall_second").get<double>();
  r.digest = j.at("state_digest").get<std::string>();
  r.rhs = j.value("rhs_evaluations", 0L);
  r.step_mean_us = r.steps > 0 ? 1e6 * r.wall_s / static_cast<double>(r.steps) : 0;
  r.cpu_to_last_step = monitor.cpu_by_role_at(r.startup_s + r.wall_s);
  for (const auto& [name, cpu] : r.cpu_to_last_step) r.cpu_to_last_step_all += cpu;
  {
    // The stepping window: from the probe's records, else the launch + start-up to the last step.
    auto since_launch_ns = [&](double s) {
      return std::chrono::duration_cast<std::chrono::nanoseconds>(t0_system.time_since_epoch()).count() +
             static_cast<std::int64_t>(s * 1e9);
    };
    HandledMessages& h = r.handled;
    std::int64_t from_ns = 0, to_ns = 0;
    if (r.probe.ok && probe_step_window(r.run_dir + ".probe.txt", static_cast<int>(sc.satellites.size()),
                                        from_ns, to_ns, h.stepping_steps)) {
      h.stepping_from = "probe";
    } else {
      h.stepping_from = "launch + start-up";
      from_ns = since_launch_ns(r.startup_s);
      to_ns = since_launch_ns(r.startup_s + r.wall_s);
      h.stepping_steps = r.steps;
    }
    h.stepping_s = 1e-9 * static_cast<double>(to_ns - from_ns);
    h.stepping_ok = h.stepping_s > 0 && h.stepping_steps > 0;
    const double from_s = 1e-9 * static_cast<double>(from_ns - since_launch_ns(0));
    read_handled(h, r.roles, monitor.cpu_by_role_at(from_s), monitor.cpu_by_role_at(from_s + h.stepping_s),
                 from_ns, to_ns);
  }
  if (!r.probe.ok) std::cout << " (" << r.probe.error << "; no step percentiles)" << std::flush;
  if (!r.probe.source_dt_s.empty()) {
    std::vector<double> us;
    for (double d : r.probe.source_dt_s) us.push_back(1e6 * d);
    r.probe_mean_us = mean_of(us);
    r.step_p50_us = percentile(us, 50);
    r.step_p99_us = percentile(us, 99);
    r.step_max_us = *std::max_element(us.begin(), us.end());
    std::vector<double> arr;
    for (double d : r.probe.arrival_dt_s) arr.push_back(1e6 * d);
    r.arrival_p99_us = percentile(arr, 99);
  }
  if (j.contains("recording")) {
    const json& rj = j.at("recording");
    r.rec.present = true;
    r.rec.file = rj.value("file", "");
    r.rec.bytes = rj.value("bytes", std::uint64_t{0});
    r.rec.messages = rj.value("messages", std::uint64_t{0});
    r.rec.chunks = rj.value("chunks", std::uint64_t{0});
    r.rec.complete = rj.value("complete", false);
    if (rj.contains("messages_per_topic")) {
      r.rec.messages_per_topic = rj.at("messages_per_topic").get<std::map<std::string, std::uint64_t>>();
    }
  }
  if (r.recording && !r.rec.present) {
    r.recording_error = "the scenario records, but summary.json has no recording block";
  } else if (r.recording && !r.rec.complete) {
    r.recording_error = "the recording " + r.rec.file + " is incomplete (no summary/footer, or truncated)";
  } else if (!r.recording && r.rec.present) {
    r.recording_error = "recording disabled, but summary.json has a recording block";
  }
  r.ok = true;
}

void run_single(const Scenario& sc, SizeResult& r) {
  const auto t0 = Clock::now();
  const SingleProcessResult s = run_single_process(sc, CouplingMode::kLockStep);
  r.single_wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.single_digest = s.state_digest;
  r.single_rhs = s.rhs_evaluations;
  r.single_speed = sc.duration_s / r.single_wall_s;
  r.single_step_us = 1e6 * r.single_wall_s / static_cast<double>(sc.steps());
}

const RoleSummary& role(const DistributedRun& r, const std::string& name) {
  static const RoleSummary none;
  auto it = r.roles.find(name);
  return it == r.roles.end() ? none : it->second;
}

// The kinds in the table's order; any other executable after them.
std::vector<std::string> kinds_in_order(const std::map<std::string, HandledByKind>& by_kind) {
  std::vector<std::string> kinds;
  for (const char* k : {"satellite", "environment", "supervisor", "recorder", "launcher"}) {
    if (by_kind.count(k)) kinds.emplace_back(k);
  }
  for (const auto& [k, v] : by_kind) {
    if (std::find(kinds.begin(), kinds.end(), k) == kinds.end()) kinds.push_back(k);
  }
  return kinds;
}

// One block of the table: each kind's counts per satellite-step (N x STEPS), the satellites' also per
// satellite process and step, and all the kinds together.
void print_handled_rows(const std::string& label, int n, std::uint64_t steps,
                        const std::map<std::string, HandledByKind>& by_kind) {
  auto row = [&](const std::string& kind, int processes, const HandledByKind& k, double divisor) {
    std::cout << std::setw(12) << label << "  " << std::left << std::setw(18) << kind << std::right
              << std::setw(6) << processes;
    for (dds::SummaryField f : {dds::kRtpsMessages, dds::kDataUser, dds::kHeartbeatUser, dds::kAckNackUser,
                                dds::kGapUser, dds::kBuiltin, dds::kSends, dds::kSendDestinations}) {
      std::cout << std::setw(f == dds::kBuiltin ? 17 : 12) << fmt(k.counts[f] / divisor, 2);
    }
    std::cout << std::setw(11) << fmt(1e6 * k.cpu_s / divisor, 1) << "\n";
  };
  const double sat_steps = static_cast<double>(n) * static_cast<double>(std::max<std::uint64_t>(steps, 1));
  HandledByKind all;
  for (const std::string& kind : kinds_in_order(by_kind)) {
    const HandledByKind& k = by_kind.at(kind);
    row(kind, k.processes, k, sat_steps);
    if (kind == "satellite" && k.processes > 0) {
      row("  per sat. process", k.processes, k,
          static_cast<double>(k.processes) * static_cast<double>(std::max<std::uint64_t>(steps, 1)));
    }
    all.processes += k.processes;
    for (std::size_t f = 0; f < dds::kSummaryFields; ++f) all.counts[f] += k.counts[f];
    all.cpu_s += k.cpu_s;
  }
  row("all", all.processes, all, sat_steps);
}

// "DDS messages handled per satellite-step": every run's transport counts, whole and stepping alone.
void print_handled(const std::vector<SizeResult>& results) {
  struct Labelled {
    std::string label;
    int n;
    const DistributedRun* r;
  };
  std::vector<Labelled> runs;
  for (const auto& r : results) {
    if (r.ok) runs.push_back({std::to_string(r.n), r.n, &r});
    if (r.norec && r.norec->ok) runs.push_back({std::to_string(r.n) + " w/o rec", r.n, &*r.norec});
  }
  auto header = [] {
    std::cout << "           N  kind               procs   RTPS msgs   DATA user   HEARTBEAT     ACKNACK"
                 "         GAP  builtin (disc.)       sends  send dest.     CPU us\n";
  };
  std::cout
      << "\nDDS messages handled per satellite-step (received; transport counters): whole run, start-up "
         "and shutdown included\n";
  header();
  for (const auto& [label, n, r] : runs) {
    if (r->handled.files == 0) {
      std::cout << std::setw(12) << label << "  no transport counts files in " << r->handled.dir << "\n";
      continue;
    }
    print_handled_rows(label, n, r->steps, r->handled.whole);
  }
  std::cout << "\nThe same, stepping only (between the first and the last step; each process's counts "
               "sampled at most 20 ms apart\nwhile messages flow)\n";
  header();
  for (const auto& [label, n, r] : runs) {
    if (r->handled.files == 0 || !r->handled.stepping_ok) continue;
    print_handled_rows(label, n, r->handled.stepping_steps, r->handled.stepping);
  }
  for (const auto& [label, n, r] : runs) {
    if (r->handled.files == 0 || !r->handled.stepping_ok) continue;
    std::cout << "  N = " << label << ": stepping " << r->handled.stepping_steps << " steps in "
              << fmt(r->handled.stepping_s, 3) << " s (window from the " << r->handled.stepping_from << ")\n";
  }
  std::cout
      << "Each figure: the count over the processes of the kind / (N x steps); \"per sat. process\": / "
         "(satellite processes\n"
         "x steps). Received by each process: RTPS messages (datagrams, shared-memory buffers); DATA "
         "(+ DATA_FRAG),\n"
         "HEARTBEAT (+ HEARTBEAT_FRAG), ACKNACK (+ NACK_FRAG) and GAP submessages of user endpoints (the "
         "run's topics);\n"
         "builtin: every submessage of builtin endpoints (SPDP participant announcements, SEDP, "
         "liveliness). Sends: messages\n"
         "a process handed to a transport for at least one destination (send dest.: those destinations). "
         "The whole run\n"
         "includes start-up (discovery) and shutdown; the stepping window does not. CPU us: the kind's "
         "sampled CPU (whole\n"
         "run: to its last sample; stepping: between the window's ends) per satellite-step. The step "
         "probe is not counted,\n"
         "its traffic is (the satellites send to it).\n";
}

struct Target {
  std::string what;
  std::string measured;
  std::string limit;
  std::optional<bool> pass;  // empty: not measured
  bool info = false;         // a comparison shown for information, not a target
};

void print_targets(const std::vector<Target>& targets) {
  std::cout << "\nTargets\n";
  for (const auto& t : targets) {
    const std::string verdict = t.info ? "info" : !t.pass ? "n/a " : (*t.pass ? "PASS" : "MISS");
    std::cout << "  " << verdict << "  " << std::left << std::setw(52) << t.what << std::right << " measured "
              << std::setw(12) << t.measured << (t.info ? "  " : "  target ") << t.limit << "\n";
  }
}

int bench_main(const Options& o) {
  std::vector<int> sizes = o.sizes;
  std::sort(sizes.begin(), sizes.end());
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
  for (int n : sizes) {
    if (n < 1 || n > 999) throw std::runtime_error("sizes must be in 1..999, got " + std::to_string(n));
  }
  const bool n2_extra = std::find(sizes.begin(), sizes.end(), 2) == sizes.end();
  if (n2_extra) sizes.insert(std::upper_bound(sizes.begin(), sizes.end(), 2), 2);
  // Domains: one per size (with the recorder), then the round trip, then one per size without the recorder.
  const int sizes_count = static_cast<int>(sizes.size());
  const int last_domain = o.domain_base + sizes_count + (o.no_recording_comparison ? 0 : sizes_count);
  if (last_domain > 232)
    throw std::runtime_error("--domain-base too high (the last domain would be " +
                             std::to_string(last_domain) + ", above 232)");
  for (const char* exe : {"constellation", "satellite", "environment", "supervisor", "recorder"}) {
    if (!fs::exists(fs::path(o.bin_dir) / exe))
      throw std::runtime_error("no " + std::string(exe) + " in --bin-dir " + o.bin_dir);
  }

  const std::string work = make_work_dir(o);
  const unsigned cores = std::thread::hardware_concurrency();
  std::cout << "constellation_bench: " << cores << " cores, load average " << load_average()
            << "; work folder " << work << "\n";
  std::cout << "scenarios: Walker-like planes at "
            << (o.full_models
                    ? "340 km, i = 53 deg, J2, GOST corotating atmosphere, IGRF to degree 10, conical "
                      "shadow, four wheels, magnetorquers and the ADCS at 10 Hz on every satellite"
                    : "500 km, i = 53 deg, J2, exponential corotating atmosphere")
            << ", one plate + body drag, step 1 s, " << fmt(o.duration_s, 0)
            << " s simulated, transport shm\n";

  // 1. Round trip first, on an otherwise idle machine.
  const int rtt_domain = o.domain_base + static_cast<int>(sizes.size());
  warn_stale_discovery_port(rtt_domain);
  std::cout << "\nround trip: " << o.rtt_warmup << " warm-up + " << o.rtt_count << " measured, domain "
            << rtt_domain << " ..." << std::flush;
  const RoundTripResult rtt = measure_round_trip(self_exe(), rtt_domain, o.rtt_warmup, o.rtt_count);
  std::cout << " median " << fmt(rtt.median_us, 1) << " us, p99 " << fmt(rtt.p99_us, 1) << " us, max "
            << fmt(rtt.max_us, 0) << " us, " << rtt.timeouts << " timeouts\n";

  // 2. Each size: the distributed run with the recorder, the same scenario in this process, then the
  // distributed run without the recorder.
  std::vector<SizeResult> results;
  bool failed = false;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    SizeResult r;
    r.n = sizes[i];
    r.domain = o.domain_base + static_cast<int>(i);
    r.extra = n2_extra && r.n == 2;
    r.run_dir = work + "/run-" + std::to_string(r.n);
    // Writes bench-N[-norec].yaml and loads it as the launcher will.
    auto scenario = [&](bool recording, int domain, std::string& yaml_path) {
      BenchScenarioParams p;
      p.satellites = r.n;
      p.duration_s = o.duration_s;
      p.domain_id = domain;
      p.recording = recording;
      p.full_models = o.full_models;
      p.environment_window_steps = o.environment_window_steps;
      yaml_path = work + "/bench-" + std::to_string(r.n) + (recording ? "" : "-norec") + ".yaml";
      const std::string yaml = bench_scenario_yaml(p);
      std::ofstream(yaml_path) << yaml;
      ScenarioOverrides ov;
      ov.duration_s = o.duration_s;
      ov.domain_id = domain;
      return load_scenario_text(yaml, yaml_path, ov);
    };
    std::string yaml_path;
    const Scenario sc = scenario(true, r.domain, yaml_path);
    std::cout << "N = " << std::setw(2) << r.n << ": " << process_count(r.n, true) << " processes, "
              << plane_count(r.n) << (plane_count(r.n) == 1 ? " plane" : " planes") << ", domain " << r.domain
              << " ..." << std::flush;
    warn_stale_discovery_port(r.domain);
    run_distributed(o, yaml_path, sc, r);
    if (!r.ok) {
      std::cout << " FAILED\n" << r.error << "\n";
      failed = true;
      results.push_back(r);
      continue;
    }
    std::cout << " distributed " << fmt(r.wall_s, 2) << " s (+" << fmt(r.startup_s, 2) << " s start-up)"
              << std::flush;
    if (!r.shutdown_error.empty()) {
      std::cout << "\n  ERROR: every step completed (summary.json complete), but the run failed at its end:\n"
                << r.shutdown_error << "\n ";
      failed = true;
    }
    if (!r.recording_error.empty()) {
      std::cout << "\n  ERROR: " << r.recording_error << "\n ";
      failed = true;
    }
    run_single(sc, r);
    r.digest_match = !r.digest.empty() && r.digest == r.single_digest;
    r.overhead = r.wall_s / r.single_wall_s;
    std::cout << ", single process " << fmt(r.single_wall_s, 2) << " s, digest "
              << (r.digest_match ? "MATCH" : "MISMATCH") << "\n";
    if (!r.digest_match) {
      std::cout << "  distributed " << r.digest << "\n  single      " << r.single_digest << "\n";
      failed = true;
    }
    if (!o.no_recording_comparison) {
      DistributedRun& b = r.norec.emplace();
      b.recording = false;
      b.domain = o.domain_base + sizes_count + 1 + static_cast<int>(i);
      b.run_dir = r.run_dir + "-norec";
      std::string norec_yaml;
      const Scenario sc_norec = scenario(false, b.domain, norec_yaml);
      std::cout << "        without recorder: " << process_count(r.n, false) << " processes, domain "
                << b.domain << " ..." << std::flush;
      warn_stale_discovery_port(b.domain);
      run_distributed(o, norec_yaml, sc_norec, b);
      if (!b.ok) {
        std::cout << " FAILED\n" << b.error << "\n";
        failed = true;
      } else {
        r.norec_digest_match = !b.digest.empty() && b.digest == r.single_digest;
        r.recording_overhead = b.speed / r.speed;
        std::cout << " distributed " << fmt(b.wall_s, 2) << " s (+" << fmt(b.startup_s, 2)
                  << " s start-up), digest " << (r.norec_digest_match ? "MATCH" : "MISMATCH") << "\n";
        if (!b.shutdown_error.empty()) {
          std::cout << "  ERROR: every step completed (summary.json complete), but the run failed at its "
                       "end:\n"
                    << b.shutdown_error << "\n";
          failed = true;
        }
        if (!b.recording_error.empty()) {
          std::cout << "  ERROR: " << b.recording_error << "\n";
          failed = true;
        }
        if (!r.norec_digest_match) {
          std::cout << "  without recorder " << b.digest << "\n  single           " << r.single_digest
                    << "\n";
          failed = true;
        }
      }
    }
    results.push_back(r);
  }

  // 3. Tables.
  std::cout << "\nSpeed and step times (stepping only; start-up separate)\n";
  std::cout << "     N  procs   sim s/wall s  single-proc  overhead  start-up s   step mean us  step p50 us  "
               "step p99 us"
               "  step max us  single step us  digest\n";
  for (const auto& r : results) {
    std::cout << std::setw(6) << r.n << std::setw(7) << process_count(r.n, r.recording);
    if (!r.ok) {
      std::cout << "   FAILED\n";
      continue;
    }
    const bool has_steps = !r.probe.source_dt_s.empty();
    std::cout << std::setw(15) << fmt(r.speed, 0) << std::setw(13) << fmt(r.single_speed, 0) << std::setw(9)
              << fmt(r.overhead, 2) << "x" << std::setw(12) << fmt(r.startup_s, 2) << std::setw(15)
              << fmt(r.step_mean_us, 1) << std::setw(13) << (has_steps ? fmt(r.step_p50_us, 1) : "-")
              << std::setw(13) << (has_steps ? fmt(r.step_p99_us, 1) : "-") << std::setw(13)
              << (has_steps ? fmt(r.step_max_us, 0) : "-") << std::setw(16) << fmt(r.single_step_us, 1)
              << "  " << (r.digest_match ? "MATCH" : "MISMATCH") << (r.extra ? "  (*)" : "")
              << (r.shutdown_error.empty() ? "" : "  (!)") << "\n";
  }
  std::cout << "\nMemory and CPU (peak resident = max VmHWM sampled at " << fmt(o.sample_hz, 0)
            << " Hz; MB = 1e6 bytes)\n";
  std::cout
      << "     N   satellite peak MB  (anon MB)   environment MB  supervisor MB  launcher MB   CPU s total"
         "   CPU s sats  CPU s env  CPU s sup  CPU us/step  wall s total\n";
  for (const auto& r : results) {
    std::cout << std::setw(6) << r.n;
    if (!r.ok) {
      std::cout << "   FAILED\n";
      continue;
    }
    const auto& sat = role(r, "satellite");
    const auto& env = role(r, "environment");
    const auto& sup = role(r, "supervisor");
    const auto& lau = role(r, "launcher");
    std::cout << std::setw(20) << fmt(mb(sat.max_vm_hwm_kib), 1) << std::setw(11)
              << ("(" + fmt(mb(sat.max_rss_anon_kib), 1) + ")") << std::setw(17)
              << fmt(mb(env.max_vm_hwm_kib), 1) << std::setw(15) << fmt(mb(sup.max_vm_hwm_kib), 1)
              << std::setw(13) << fmt(mb(lau.max_vm_hwm_kib), 1) << std::setw(14) << fmt(r.cpu_s, 2)
              << std::setw(13) << fmt(sat.cpu_s, 2) << std::setw(11) << fmt(env.cpu_s, 2) << std::setw(11)
              << fmt(sup.cpu_s, 2) << std::setw(13)
              << fmt(1e6 * r.cpu_s / static_cast<double>(std::max<std::uint64_t>(r.steps, 1)), 0)
              << std::setw(14) << fmt(r.launcher_wall_s, 2) << "\n";
  }
  if (n2_extra) std::cout << "(*) N = 2 is run for the round-trip comparison even when not asked for.\n";
  for (const auto& r : results) {
    if (!r.shutdown_error.empty()) {
      std::cout << "(!) N = " << r.n << ": all steps completed, but the run failed when its processes left "
                << "(an error; see above).\n";
    }
  }
  std::cout
      << "Step p50/p99/max: differences between consecutive steps of the latest source timestamp of the "
         "satellites'\nstates, read by a best-effort DDS reader in a probe process (one more reader per "
         "state "
         "writer: it costs\nthe run some CPU, see docs/benchmark.md; --no-step-probe runs without it).\nStep "
         "mean: wall_seconds / steps of summary.json. CPU s total: the "
         "launcher and every process it reaped (wait4),\nstart-up and shutdown included; the per-role CPU is "
         "sampled (up to 1/"
      << fmt(o.sample_hz, 0) << " s short per process).\n";
  for (const auto& r : results) {
    if (r.ok && r.probe.ok && r.probe.complete_steps < r.steps + 1) {
      std::cout << "note: N = " << r.n << ": the probe saw " << r.probe.complete_steps << " of "
                << r.steps + 1 << " steps complete (matched " << r.probe.matched_writers << " writers)\n";
    }
  }

  // Recording: the default run (with the recorder) against the same scenario without it.
  std::cout
      << "\nRecording (with = the runs above, as `constellation run` does by default; without = the same "
         "scenario with\nrecording: {enabled: false}"
      << (o.no_recording_comparison ? ", not run: --no-recording-comparison" : "") << ")\n";
  std::cout
      << "     N   sim s/wall s with  without  overhead  start-up s with/w-o  bytes/sat-step    messages"
         "   recorder CPU s (of total)   to last step (of all)   extra CPU s total/to last   recorder "
         "peak MB  complete\n";
  auto pct = [](double part, double whole) {
    return whole > 0 ? " (" + fmt(100 * part / whole, 1) + " %)" : std::string(" (-)");
  };
  for (const auto& r : results) {
    std::cout << std::setw(6) << r.n;
    if (!r.ok) {
      std::cout << "   FAILED\n";
      continue;
    }
    const bool base = r.norec && r.norec->ok;
    const auto& rec = role(r, "recorder");
    const bool seen = rec.processes > 0;
    const auto at = r.cpu_to_last_step.find("recorder");
    const double rec_to_last = at == r.cpu_to_last_step.end() ? 0 : at->second;
    const double sat_steps =
        static_cast<double>(r.n) * static_cast<double>(std::max<std::uint64_t>(r.steps, 1));
    const std::string without = base ? fmt(r.norec->speed, 0) : r.norec ? "FAILED" : "-";
    std::cout << std::setw(19) << fmt(r.speed, 0) << std::setw(9) << without << std::setw(10)
              << (base ? fmt(r.recording_overhead, 2) + "x" : "-") << std::setw(21)
              << (fmt(r.startup_s, 2) + " / " + (base ? fmt(r.norec->startup_s, 2) : "-")) << std::setw(16)
              << (r.rec.present ? fmt(static_cast<double>(r.rec.bytes) / sat_steps, 1) : "-") << std::setw(12)
              << (r.rec.present ? std::to_string(r.rec.messages) : "-") << std::setw(26)
              << (seen ? fmt(rec.cpu_s, 2) + pct(rec.cpu_s, r.cpu_s) : "-") << std::setw(24)
              << (seen ? fmt(rec_to_last, 2) + pct(rec_to_last, r.cpu_to_last_step_all) : "-")
              << std::setw(28)
              << (base ? fmt(r.cpu_s - r.norec->cpu_s, 2) + " / " +
                             fmt(r.cpu_to_last_step_all - r.norec->cpu_to_last_step_all, 2)
                       : "-")
              << std::setw(19) << (seen ? fmt(mb(rec.max_vm_hwm_kib), 1) : "-") << std::setw(10)
              << (!r.rec.present   ? "-"
                  : r.rec.complete ? "yes"
                                   : "NO")
              << "\n";
  }
  std::cout
      << "Overhead: speed without / speed with the recorder (stepping only). Bytes per satellite-step: "
         "recording.mcap / (N x steps).\nRecorder CPU: sampled from /proc (role \"recorder\"), of the "
         "whole run (share of CPU s total, wait4) and up to\nthe last step (start-up + stepping after "
         "the launch; share of every role's sampled CPU by then).\nExtra CPU s: CPU with the recorder "
         "- without it, for the whole run (wait4) and up to the last step (sampled):\nthe recorder, the "
         "writers' extra deliveries and acknowledgements and, in the total, the launcher reading\nthe "
         "recording back for summary.json.\n";
  for (const auto& r : results) {
    if (!r.ok) continue;
    const int seen = role(r, "recorder").processes;
    if (seen != 1) {
      std::cout << "note: N = " << r.n << ": the process monitor saw " << seen
                << " recorder processes in the run with the recorder (expected 1)\n";
    }
    if (r.norec && r.norec->ok && role(*r.norec, "recorder").processes != 0) {
      std::cout << "note: N = " << r.n << ": the process monitor saw a recorder in the run without it\n";
    }
  }

  print_handled(results);

  // 4. Cost growth.
  std::vector<double> xs, ys, ys_single;
  for (const auto& r : results) {
    if (!r.ok) continue;
    xs.push_back(r.n);
    ys.push_back(r.step_mean_us);
    ys_single.push_back(r.single_step_us);
  }
  const LineFit fit = fit_line(xs, ys);
  const LineFit fit_single = fit_line(xs, ys_single);
  std::cout << "\nCost growth (mean wall per step vs N, least squares over N =";
  for (double x : xs) std::cout << " " << x;
  std::cout << ")\n";
  if (fit.valid) {
    std::cout << "  distributed:    " << fmt(fit.intercept, 1) << " us + " << fmt(fit.slope, 2)
              << " us per satellite per step\n";
    std::cout << "  single process: " << fmt(fit_single.intercept, 1) << " us + " << fmt(fit_single.slope, 2)
              << " us per satellite per step\n";
  }
  for (std::size_t i = 1; i < results.size(); ++i) {
    const auto& a = results[i - 1];
    const auto& b = results[i];
    if (!a.ok || !b.ok) continue;
    std::cout << "  N " << a.n << " -> " << b.n << ": "
              << fmt((b.step_mean_us - a.step_mean_us) / (b.n - a.n), 2)
              << " us per added satellite per step\n";
  }

  // 5. Targets and the NASA 42 baseline.
  auto find = [&](int n) -> const SizeResult* {
    for (const auto& r : results) {
      if (r.n == n && r.ok) return &r;
    }
    return nullptr;
  };
  std::vector<Target> targets;
  for (int n : {1, 2, 4}) {
    const SizeResult* r = find(n);
    if (r == nullptr && n != 2 && std::find(sizes.begin(), sizes.end(), n) == sizes.end()) continue;
    targets.push_back({"speed at N = " + std::to_string(n) + " (sim s per wall s)",
                       r ? fmt(r->speed, 0) + "x" : "-", ">= 5000x",
                       r ? std::optional<bool>(r->speed >= 5000) : std::nullopt});
  }
  {
    const SizeResult* r = find(16);
    targets.push_back({"speed at N = 16", r ? fmt(r->speed, 0) + "x" : "-", ">= 1000x",
                       r ? std::optional<bool>(r->speed >= 1000) : std::nullopt});
  }
  {
    const SizeResult* r = find(50);
    targets.push_back({"speed at N = 50 (NASA 42: 306x)", r ? fmt(r->speed, 0) + "x" : "-", ">= 306x",
                       r ? std::optional<bool>(r->speed >= 306) : std::nullopt});
  }
  {
    const SizeResult* r = find(16);
    targets.push_back({"distribution overhead at N = 16 (distributed/single)",
                       r ? fmt(r->overhead, 2) + "x" : "-", "<= 1.5x",
                       r ? std::optional<bool>(r->overhead <= 1.5) : std::nullopt});
  }
  {
    const SizeResult* r = find(16);
    const bool base = r != nullptr && r->norec && r->norec->ok;
    targets.push_back({"recording overhead at N = 16 (without/with)",
                       base ? fmt(r->recording_overhead, 2) + "x" : "-", "<= 1.5x",
                       base ? std::optional<bool>(r->recording_overhead <= 1.5) : std::nullopt});
  }
  {
    long worst = 0;
    int at = 0;
    for (const auto& r : results) {
      if (r.ok && role(r, "satellite").max_vm_hwm_kib > worst) {
        worst = role(r, "satellite").max_vm_hwm_kib;
        at = r.n;
      }
    }
    targets.push_back({"peak resident per satellite process (worst N = " + std::to_string(at) + ")",
                       fmt(mb(worst), 1) + " MB", "<= 60 MB",
                       worst > 0 ? std::optional<bool>(mb(worst) <= 60.0) : std::nullopt});
  }
  {
    const SizeResult* r = find(2);
    const double limit = 3 * rtt.median_us;
    targets.push_back({"mean step at N = 2 vs 3 x round-trip median",
                       r ? fmt(r->step_mean_us, 1) + " us" : "-", "<= " + fmt(limit, 1) + " us",
                       r ? std::optional<bool>(r->step_mean_us <= limit) : std::nullopt});
    if (r != nullptr && !r->probe.source_dt_s.empty()) {
      targets.push_back({"p99 step at N = 2 vs 3 x round-trip p99", fmt(r->step_p99_us, 1) + " us",
                         std::string(r->step_p99_us <= 3 * rtt.p99_us ? "within" : "above") +
                             " 3 x p99 = " + fmt(3 * rtt.p99_us, 1) + " us",
                         std::optional<bool>(r->step_p99_us <= 3 * rtt.p99_us), true});
    }
  }
  print_targets(targets);

  std::cout << "\nBaseline: NASA 42 (one process), sim s per wall s\n";
  std::cout << "     N       42   distributed   (ratio)   single-proc   (ratio)\n";
  for (const auto& [n, v] : kNasa42) {
    const SizeResult* r = find(n);
    std::cout << std::setw(6) << n << std::setw(9) << fmt(v, 0);
    if (r == nullptr) {
      std::cout << "   (N = " << n << " not run)\n";
      continue;
    }
    std::cout << std::setw(14) << fmt(r->speed, 0) << std::setw(10) << ("(" + fmt(r->speed / v, 2) + ")")
              << std::setw(14) << fmt(r->single_speed, 0) << std::setw(10)
              << ("(" + fmt(r->single_speed / v, 2) + ")") << "\n";
  }

  // End to end, as a user waits for it: simulated seconds over the launcher's whole life (start-up, run,
  // shutdown), against the single-process simulator's end-to-end figures of the same models.
  std::cout << "\nEnd to end (start-up and shutdown included), sim s per wall s"
            << (o.full_models ? ", full models" : "") << "\n";
  std::cout << "     N   launcher wall s   end-to-end   stepping only   42 (same models)\n";
  for (const SizeResult& r : results) {
    if (!r.ok) continue;
    const auto& ref = o.full_models ? kNasa42FullModels : kNasa42;
    const auto it = ref.find(r.n);
    std::cout << std::setw(6) << r.n << std::setw(18) << fmt(r.launcher_wall_s, 2) << std::setw(13)
              << fmt(o.duration_s / std::max(r.launcher_wall_s, 1e-9), 0) << std::setw(16) << fmt(r.speed, 0)
              << std::setw(19) << (it == ref.end() ? std::string("-") : fmt(it->second, 0)) << "\n";
  }

  // 6. JSON.
  if (!o.json_path.empty()) {
    json j;
    j["machine"] = {{"cores", cores}, {"load_average_at_start", load_average()}};
    j["options"] = {{"sizes", o.sizes},
                    {"duration_s", o.duration_s},
                    {"step_s", 1.0},
                    {"transport", "shm"},
                    {"domain_base", o.domain_base},
                    {"sample_hz", o.sample_hz},
                    {"recording_comparison", !o.no_recording_comparison}};
    j["round_trip"] = {{"warmup", o.rtt_warmup},   {"measured", rtt.rtt_us.size()},
                       {"timeouts", rtt.timeouts}, {"median_us", rtt.median_us},
                       {"p99_us", rtt.p99_us},     {"max_us", rtt.max_us},
                       {"domain", rtt_domain}};
    // The figures of one distributed run, and its processes by role.
    auto distributed_json = [](const DistributedRun& r) -> json {
      return {{"wall_s", r.wall_s},
              {"startup_s", r.startup_s},
              {"sim_seconds_per_wall_second", r.speed},
              {"launcher_wall_s", r.launcher_wall_s},
              {"step_mean_us", r.step_mean_us},
              {"probe_step_mean_us", r.probe_mean_us},
              {"step_p50_us", r.step_p50_us},
              {"step_p99_us", r.step_p99_us},
              {"step_max_us", r.step_max_us},
              {"step_p99_arrival_us", r.arrival_p99_us},
              {"probe_complete_steps", r.probe.complete_steps},
              {"probe_samples", r.probe.samples},
              {"probe_matched_writers", r.probe.matched_writers},
              {"cpu_s_total", r.cpu_s},
              {"cpu_s_sampled_to_last_step", r.cpu_to_last_step_all},
              {"rhs_evaluations", r.rhs},
              {"state_digest", r.digest}};
    };
    auto roles_json = [](const DistributedRun& r) {
      json mem = json::object();
      for (const auto& [name, s] : r.roles) {
        mem[name] = {{"processes", s.processes},
                     {"peak_vm_hwm_mb", mb(s.max_vm_hwm_kib)},
                     {"peak_rss_anon_mb", mb(s.max_rss_anon_kib)},
                     {"cpu_s_sampled", s.cpu_s}};
      }
      return mem;
    };
    // The recording of the run with the recorder, and its cost against the run without it.
    auto recording_json = [](const SizeResult& r) {
      json rj;
      rj["enabled"] = r.recording;
      if (r.rec.present) {
        const double sat_steps =
            static_cast<double>(r.n) * static_cast<double>(std::max<std::uint64_t>(r.steps, 1));
        rj["file"] = r.rec.file;
        rj["bytes"] = r.rec.bytes;
        rj["bytes_per_satellite_step"] = static_cast<double>(r.rec.bytes) / sat_steps;
        rj["messages"] = r.rec.messages;
        rj["messages_per_satellite_step"] = static_cast<double>(r.rec.messages) / sat_steps;
        rj["messages_per_topic"] = r.rec.messages_per_topic;
        rj["chunks"] = r.rec.chunks;
        rj["complete"] = r.rec.complete;
      }
      if (!r.recording_error.empty()) rj["error"] = r.recording_error;
      const RoleSummary& rec = role(r, "recorder");
      rj["recorder_processes_seen"] = rec.processes;
      rj["recorder_cpu_s_sampled"] = rec.cpu_s;
      rj["recorder_cpu_share_of_total"] = r.cpu_s > 0 ? rec.cpu_s / r.cpu_s : 0.0;
      const auto at = r.cpu_to_last_step.find("recorder");
      const double rec_to_last = at == r.cpu_to_last_step.end() ? 0 : at->second;
      rj["recorder_cpu_s_to_last_step"] = rec_to_last;
      rj["recorder_cpu_share_to_last_step"] =
          r.cpu_to_last_step_all > 0 ? rec_to_last / r.cpu_to_last_step_all : 0.0;
      rj["recorder_peak_vm_hwm_mb"] = mb(rec.max_vm_hwm_kib);
      rj["recorder_peak_rss_anon_mb"] = mb(rec.max_rss_anon_kib);
      if (r.norec && r.norec->ok) {
        rj["overhead_without_over_with"] = r.recording_overhead;
        rj["extra_cpu_s_total"] = r.cpu_s - r.norec->cpu_s;
        rj["extra_cpu_s_to_last_step"] = r.cpu_to_last_step_all - r.norec->cpu_to_last_step_all;
      }
      return rj;
    };
    // The DDS messages handled (transport counts): by kind, totals and per satellite-step.
    auto handled_json = [](const DistributedRun& r, int n) {
      auto by_kind = [n](const std::map<std::string, HandledByKind>& m, std::uint64_t steps) {
        const double sat_steps =
            static_cast<double>(n) * static_cast<double>(std::max<std::uint64_t>(steps, 1));
        json k = json::object();
        for (const auto& [kind, h] : m) {
          json totals = json::object(), per = json::object(), per_process = json::object();
          for (std::size_t f = 0; f < dds::kSummaryFields; ++f) {
            const char* name = dds::summary_field_name(static_cast<dds::SummaryField>(f));
            totals[name] = h.counts[f];
            per[name] = h.counts[f] / sat_steps;
            per_process[name] = h.counts[f] / (std::max(h.processes, 1) *
                                               static_cast<double>(std::max<std::uint64_t>(steps, 1)));
          }
          k[kind] = {{"processes", h.processes},  {"totals", totals},
                     {"per_satellite_step", per}, {"per_process_step", per_process},
                     {"cpu_s_sampled", h.cpu_s},  {"cpu_us_per_satellite_step", 1e6 * h.cpu_s / sat_steps}};
        }
        return k;
      };
      json j;
      j["counts_dir"] = r.handled.dir;
      j["files"] = r.handled.files;
      j["whole_run"] = {{"steps", r.steps}, {"by_kind", by_kind(r.handled.whole, r.steps)}};
      if (r.handled.stepping_ok) {
        j["stepping"] = {{"window_from", r.handled.stepping_from},
                         {"window_s", r.handled.stepping_s},
                         {"steps", r.handled.stepping_steps},
                         {"by_kind", by_kind(r.handled.stepping, r.handled.stepping_steps)}};
      }
      return j;
    };
    json runs = json::array();
    for (const auto& r : results) {
      json x;
      x["satellites"] = r.n;
      x["processes"] = process_count(r.n, r.recording);
      x["domain"] = r.domain;
      x["only_for_round_trip_comparison"] = r.extra;
      x["ok"] = r.ok;
      if (!r.ok) {
        x["error"] = r.error;
        runs.push_back(x);
        continue;
      }
      if (!r.shutdown_error.empty()) x["error_after_completion"] = r.shutdown_error;
      x["steps"] = r.steps;
      x["distributed"] = distributed_json(r);
      x["processes_by_role"] = roles_json(r);
      x["monitor_samples"] = r.monitor_samples;
      x["single_process"] = {{"wall_s", r.single_wall_s},
                             {"sim_seconds_per_wall_second", r.single_speed},
                             {"step_mean_us", r.single_step_us},
                             {"rhs_evaluations", r.single_rhs},
                             {"state_digest", r.single_digest}};
      x["digest_match"] = r.digest_match;
      x["distribution_overhead"] = r.overhead;
      x["recording"] = recording_json(r);
      x["dds_messages_handled"] = handled_json(r, r.n);
      if (r.norec) {
        const DistributedRun& b = *r.norec;
        json w;
        w["domain"] = b.domain;
        w["processes"] = process_count(r.n, false);
        w["ok"] = b.ok;
        if (!b.ok) {
          w["error"] = b.error;
        } else {
          if (!b.shutdown_error.empty()) w["error_after_completion"] = b.shutdown_error;
          if (!b.recording_error.empty()) w["recording_error"] = b.recording_error;
          w["steps"] = b.steps;
          w["distributed"] = distributed_json(b);
          w["processes_by_role"] = roles_json(b);
          w["monitor_samples"] = b.monitor_samples;
          w["digest_match"] = r.norec_digest_match;
          w["dds_messages_handled"] = handled_json(b, r.n);
        }
        x["without_recording"] = w;
      }
      runs.push_back(x);
    }
    j["runs"] = runs;
    j["cost_growth"] = {{"distributed_us_per_satellite_per_step", fit.slope},
                        {"distributed_intercept_us", fit.intercept},
                        {"single_process_us_per_satellite_per_step", fit_single.slope},
                        {"single_process_intercept_us", fit_single.intercept}};
    json tj = json::array();
    for (const auto& t : targets) {
      tj.push_back({{"target", t.what},
                    {"measured", t.measured},
                    {"limit", t.limit},
                    {"result", t.info    ? "info"
                               : !t.pass ? "n/a"
                                         : (*t.pass ? "PASS" : "MISS")}});
    }
    j["targets"] = tj;
    j["nasa42_baseline"] = {{"1", 7100}, {"2", 5300}, {"10", 1460}, {"50", 306}};
    std::ofstream out(o.json_path);
    if (!out) throw std::runtime_error("cannot write " + o.json_path);
    out << j.dump(2) << "\n";
    std::cout << "\nresults written to " << o.json_path << "\n";
  }

  if (failed) {
    std::cout << "\nconstellation_bench: errors (see above); the work folder is kept: " << work << "\n";
    return 1;
  }
  if (o.keep || !o.work_dir.empty()) {
    std::cout << "work folder kept: " << work << "\n";
  } else {
    std::error_code ec;
    fs::remove_all(work, ec);
  }
  return 0;
}

}  // namespace
}  // namespace cs::bench

int main(int argc, char** argv) {
  cs::bench::Options o;
  CLI::App app{
      "constellation_bench: speed, start-up, per-step times, memory and CPU of `constellation run` at "
      "several "
      "constellation sizes, against the same models in one process and a Fast DDS round trip "
      "(docs/benchmark.md)"};
  app.add_option("--sizes", o.sizes, "numbers of satellites, comma-separated (N = 2 is always added)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "simulated seconds per run (step 1 s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--domain-base", o.domain_base, "DDS domain of the first size; the others follow")
      ->check(CLI::Range(0, 200))
      ->capture_default_str();
  app.add_option("--json", o.json_path, "also write the results to this JSON file");
  app.add_option("--work-dir", o.work_dir,
                 "folder for scenarios and run results (kept; default: a temporary one)");
  app.add_flag("--keep", o.keep, "keep the temporary work folder");
  app.add_option(
         "--bin-dir", o.bin_dir,
         "folder of constellation, satellite, environment, supervisor and recorder (e.g. a copy, so that a "
         "rebuild during the benchmark cannot disturb it)")
      ->check(CLI::ExistingDirectory)
      ->capture_default_str();
  app.add_option("--rtt-warmup", o.rtt_warmup, "round trips before the measured ones")->capture_default_str();
  app.add_option("--rtt-count", o.rtt_count, "measured round trips")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--run-timeout", o.run_timeout_s, "seconds after which a run is stopped as failed")
      ->capture_default_str();
  app.add_option("--sample-hz", o.sample_hz, "rate of the /proc memory sampling")
      ->check(CLI::Range(1.0, 200.0))
      ->capture_default_str();
  app.add_flag("--no-step-probe", o.no_step_probe,
               "no DDS reader on the state stream (no step percentiles; measures the probe's own cost)");
  app.add_flag("--no-recording-comparison", o.no_recording_comparison,
               "skip the second distributed run per N without the recorder (the baseline of the recording's "
               "cost)");
  app.add_flag("--full-models", o.full_models,
               "the full-models case: 340 km, GOST co-rotating, IGRF 10, conical shadow, four wheels, "
               "magnetorquers and the ADCS at 10 Hz on every satellite");
  app.add_option("--environment-window", o.environment_window_steps,
                 "run.environment_window_steps of the scenarios (1 = a sample per step; default: the "
                 "scenario default, 10)")
      ->check(CLI::Range(1, 100));
  app.add_flag("--pong", o.pong, "internal: the echo side of the round trip")->group("");
  app.add_option("--rtt-domain", o.rtt_domain, "internal: domain of --pong")->group("");
  app.add_flag("--probe", o.probe, "internal: the per-step timing probe of a run")->group("");
  app.add_option("--probe-domain", o.probe_opts.domain_id, "internal")->group("");
  app.add_option("--probe-partition", o.probe_opts.partition, "internal")->group("");
  app.add_option("--probe-satellites", o.probe_opts.satellites, "internal")->group("");
  app.add_option("--probe-steps", o.probe_opts.steps, "internal")->group("");
  app.add_option("--probe-out", o.probe_opts.out_path, "internal")->group("");
  CLI11_PARSE(app, argc, argv);
  try {
    if (o.pong) return cs::bench::run_pong(o.rtt_domain);
    if (o.probe) return cs::bench::run_probe_child(o.probe_opts);
    return cs::bench::bench_main(o);
  } catch (const std::exception& e) {
    std::cerr << "constellation_bench: " << e.what() << std::endl;
    return 1;
  }
}
