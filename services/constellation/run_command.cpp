// `constellation run SCENARIO`: validates, makes the result folder, starts supervisor, environment and one
// process per satellite (each with its own log), shows progress, and stops everything cleanly on Ctrl-C or
// when any process dies — naming it and showing the tail of its log. No process is left behind.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <nlohmann/json.hpp>

#include "ProcessStatusPubSubTypes.h"
#include "commands.h"
#include "dds/qos_profiles.h"
#include "dds/run_participant.h"
#include "dds/topic_names.h"
#include "process/child_process.h"
#include "process/shutdown_signal.h"
#include "recording/mcap_reader.h"
#include "recording_commands.h"
#include "scenario/scenario_loader.h"

namespace cs {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string executable_dir() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

std::string timestamp() {
  auto t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  std::ostringstream s;
  s << std::put_time(&tm, "%Y%m%d-%H%M%S");
  return s.str();
}

std::string make_run_id() {
  std::ostringstream s;
  s << std::hex << ::getpid() << "-" << (Clock::now().time_since_epoch().count() & 0xffffffffffULL);
  return s.str();
}

// Child exits collected by a reaper thread that wakes the launcher's WaitSet. The thread shares its state
// through a shared_ptr, so that the launcher may go away while the thread still waits (it never returns).
class Reaper {
 public:
  explicit Reaper(fdds::GuardCondition& wake) : shared_(std::make_shared<Shared>()) { shared_->wake = &wake; }
  ~Reaper() {
    std::lock_guard<std::mutex> lock(shared_->m);
    shared_->wake = nullptr;
  }
  void start() {
    std::thread([sh = shared_] {
      for (;;) {
        int status = 0;
        pid_t pid = ::waitpid(-1, &status, 0);
        std::unique_lock<std::mutex> lock(sh->m);
        if (pid < 0) {
          if (errno == ECHILD) {
            sh->cv.wait(lock, [&] { return sh->more_children; });
            sh->more_children = false;
          }
          continue;
        }
        sh->exits.emplace_back(pid, status);
        if (sh->wake != nullptr) sh->wake->set_trigger_value(true);
      }
    }).detach();
  }
  void child_started() {
    std::lock_guard<std::mutex> lock(shared_->m);
    shared_->more_children = true;
    shared_->cv.notify_all();
  }
  std::vector<std::pair<pid_t, int>> take() {
    std::lock_guard<std::mutex> lock(shared_->m);
    auto out = std::move(shared_->exits);
    shared_->exits.clear();
    return out;
  }

 private:
  struct Shared {
    std::mutex m;
    std::condition_variable cv;
    bool more_children = false;
    fdds::GuardCondition* wake = nullptr;
    std::vector<std::pair<pid_t, int>> exits;
  };
  std::shared_ptr<Shared> shared_;
};

// What summary.json says of the recording: read back from the file itself (so it is what a reader gets).
nlohmann::json describe_recording(const std::string& path) {
  recording::McapReader reader(path);
  std::map<std::string, std::uint64_t> counts;
  const recording::McapReadReport r = reader.read(
      [&](const recording::McapMessageView& m) { ++counts[reader.channels().at(m.channel_id).topic]; });
  for (const auto& [id, ch] : reader.channels()) counts.emplace(ch.topic, 0);
  nlohmann::json j;
  j["file"] = path;
  j["bytes"] = std::filesystem::file_size(path);
  j["messages"] = r.messages;
  j["messages_per_topic"] = counts;
  j["chunks"] = r.chunks;
  j["complete"] = r.has_summary && r.has_footer && !r.truncated;
  return j;
}

class Launcher {
 public:
  Launcher(const RunCommandOptions& o, Scenario sc) : o_(o), sc_(std::move(sc)), reaper_(wake_) {}

  int run() {
    run_id_ = make_run_id();
    out_dir_ = o_.out_dir.empty() ? "results/" + sc_.name + "-" + timestamp() : o_.out_dir;
    fs::create_directories(out_dir_ + "/logs");
    out_dir_ = fs::canonical(out_dir_).string();
    start_shutdown_watch([this](int) { wake_.set_trigger_value(true); });
    reaper_.start();
    open_progress_reader();
    try {
      start_processes();
    } catch (const std::exception& e) {
      std::cerr << "constellation: " << e.what() << std::endl;
      stop_all();
      return 1;
    }
    return watch();
  }

 private:
  std::vector<std::string> common_args(const std::string& exe) const {
    std::vector<std::string> a{exe,
                               "--scenario",
                               fs::absolute(o_.scenario).string(),
                               "--run-id",
                               run_id_,
                               "--domain",
                               std::to_string(sc_.run.domain_id),
                               "--transport",
                               to_string(sc_.run.transport)};
    if (o_.duration_s) a.insert(a.end(), {"--duration", std::to_string(*o_.duration_s)});
    if (o_.debug_jitter_us)
      a.insert(a.end(), {"--debug-publish-jitter-us", std::to_string(*o_.debug_jitter_us)});
    return a;
  }

  void spawn(const std::string& name, std::vector<std::string> args) {
    std::string log = out_dir_ + "/logs/" + name + ".log";
    std::replace(log.begin() + static_cast<long>(out_dir_.size()) + 6, log.end(), '/', '-');
    children_.push_back(spawn_child(name, args, log));
    reaper_.child_started();
  }

  void start_processes() {
    const std::string bin = executable_dir();
    auto sup = common_args(bin + "/supervisor");
    sup.insert(sup.end(), {"--out", out_dir_});
    if (o_.realtime) sup.insert(sup.end(), {"--realtime", std::to_string(*o_.realtime)});
    auto start_sats = [&] {
      for (const auto& s : sc_.satellites) {
        auto a = common_args(bin + "/satellite");
        a.insert(a.end(), {"--id", s.id});
        spawn(dds::satellite_process_name(s.id), a);
      }
    };
    if (sc_.recording.enabled) {
      auto rec = common_args(bin + "/recorder");
      rec.insert(rec.end(), {"--file", recording_path()});
      spawn("recorder", rec);
    }
    if (o_.start_order == "satellites-first") {
      std::vector<SatelliteSpec> rev(sc_.satellites.rbegin(), sc_.satellites.rend());
      for (const auto& s : rev) {
        auto a = common_args(bin + "/satellite");
        a.insert(a.end(), {"--id", s.id});
        spawn(dds::satellite_process_name(s.id), a);
      }
      spawn("environment", common_args(bin + "/environment"));
      spawn("supervisor", sup);
    } else {
      spawn("supervisor", sup);
      spawn("environment", common_args(bin + "/environment"));
      start_sats();
    }
    if (!o_.quiet) {
      std::cout << "constellation: run " << run_id_ << " of '" << sc_.name << "': " << children_.size()
                << " processes on DDS domain " << sc_.run.domain_id << " (" << to_string(sc_.run.transport)
                << "), results in " << out_dir_ << std::endl;
    }
  }

  std::string recording_path() const { return out_dir_ + "/recording.mcap"; }

  void open_progress_reader() {
    dds::ParticipantOptions po;
    po.domain_id = sc_.run.domain_id;
    po.transport = sc_.run.transport;
    po.name = "constellation@" + run_id_;
    po.expected_participants = static_cast<int>(sc_.satellites.size()) + 8;
    dds_ = std::make_unique<dds::RunParticipant>(po, run_id_);
    status_reader_ =
        dds_->reader(dds_->topic<constellation::ProcessStatusPubSubType>(dds::kProcessStatusTopic),
                     dds::latched_reader_qos(false, static_cast<int>(sc_.satellites.size()) + 16));
    waitset_.attach_condition(wake_);
    auto& c = status_reader_->get_statuscondition();
    c.set_enabled_statuses(fdds::StatusMask::data_available());
    waitset_.attach_condition(c);
  }

  ChildProcess* find(pid_t pid) {
    for (auto& c : children_) {
      if (c.pid == pid) return &c;
    }
    return nullptr;
  }

  void record_exits() {
    for (auto [pid, status] : reaper_.take()) {
      ChildProcess* c = find(pid);
      if (c == nullptr) continue;
      c->running = false;
      c->signaled = WIFSIGNALED(status);
      c->signal = c->signaled ? WTERMSIG(status) : 0;
      c->exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      exit_order_.push_back(c->name);
    }
  }

  bool any_running() const {
    return std::any_of(children_.begin(), children_.end(), [](const ChildProcess& c) { return c.running; });
  }

  // SIGTERM to every running child, then SIGKILL to whatever is left after the grace period.
  void stop_all(double grace_s = 4.0) {
    for (auto& c : children_) {
      if (c.running) ::kill(c.pid, SIGTERM);
    }
    wait_children(grace_s);
    for (auto& c : children_) {
      if (c.running) ::kill(c.pid, SIGKILL);
    }
    wait_children(2.0);
  }

  void wait_children(double seconds) {
    const auto deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    while (any_running() && Clock::now() < deadline) {
      fdds::ConditionSeq active;
      waitset_.wait(active, eprosima::fastrtps::Duration_t(0, 100000000));
      wake_.set_trigger_value(false);
      record_exits();
      drain_status();
    }
  }

  void drain_status() {
    constellation::ProcessStatus st;
    fdds::SampleInfo info;
    while (status_reader_->take_next_sample(&st, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || st.run_id().to_string() != run_id_) continue;
      if (st.role() == constellation::ROLE_SATELLITE) sat_step_[st.name().to_string()] = st.step();
      if (st.role() == constellation::ROLE_SATELLITE && st.wall_s() > 0)
        last_wall_ = std::max(last_wall_, st.wall_s());
    }
  }

  void show_progress(bool force) {
    if (o_.quiet) return;
    if (!force && Clock::now() - last_progress_ < std::chrono::milliseconds(isatty(2) ? 250 : 2000)) return;
    last_progress_ = Clock::now();
    std::uint64_t min_step = sat_step_.size() == sc_.satellites.size() ? UINT64_MAX : 0;
    for (const auto& [n, s] : sat_step_) min_step = std::min(min_step, s);
    if (min_step == UINT64_MAX) min_step = 0;
    const double t = static_cast<double>(min_step) * sc_.step_s;
    const double pct = 100.0 * t / sc_.duration_s;
    std::ostringstream line;
    line << std::fixed << std::setprecision(0) << "t = " << t << " s / " << sc_.duration_s << " s  ("
         << std::setprecision(1) << pct << " %)  " << std::setprecision(0)
         << (last_wall_ > 0 ? t / last_wall_ : 0.0) << "x real time";
    if (isatty(2)) {
      std::cerr << "\r" << line.str() << "    " << std::flush;
    } else {
      std::cerr << line.str() << std::endl;
    }
    progress_shown_ = true;
  }

  void end_progress_line() {
    if (progress_shown_ && isatty(2)) std::cerr << std::endl;
  }

  int report_failure() {
    end_progress_line();
    // A short grace so that related exits (peers noticing the loss) are collected before reporting.
    wait_children(0.3);
    std::vector<const ChildProcess*> failed;
    for (const auto& name : exit_order_) {
      for (const auto& c : children_) {
        if (c.name == name && !c.running && (c.signaled || c.exit_code != 0)) failed.push_back(&c);
      }
    }
    stop_all();
    if (failed.empty()) {
      std::cerr << "constellation: a process ended before the run completed" << std::endl;
    }
    for (std::size_t i = 0; i < failed.size() && i < 3; ++i) {
      const ChildProcess& c = *failed[i];
      std::cerr << "constellation: process " << c.name << " (pid " << c.pid << ") " << c.describe_exit()
                << (i == 0 ? "" : " (after the first failure)") << "; last lines of " << c.log_path << ":\n"
                << tail_lines(c.log_path, 8);
    }
    std::cerr << "constellation: run failed; all processes stopped; logs in " << out_dir_ << "/logs"
              << std::endl;
    if (sc_.recording.enabled && fs::exists(recording_path())) {
      try {
        const nlohmann::json rec = describe_recording(recording_path());
        std::cerr << "constellation: the recording holds " << rec["messages"].get<std::uint64_t>()
                  << " messages up to the failure"
                  << (rec["complete"].get<bool>() ? "" : " (file not closed)") << ": " << recording_path()
                  << std::endl;
        add_to_summary("recording", rec);
      } catch (const std::exception& e) {
        std::cerr << "constellation: the recording does not read: " << e.what() << std::endl;
      }
    }
    return 1;
  }

  int watch() {
    bool supervisor_done = false;
    for (;;) {
      fdds::ConditionSeq active;
      waitset_.wait(active, eprosima::fastrtps::Duration_t(0, 250000000));
      wake_.set_trigger_value(false);
      if (shutdown_requested()) {
        end_progress_line();
        std::cerr << "constellation: interrupted (signal " << shutdown_signal_number()
                  << "); stopping every process" << std::endl;
        stop_all();
        return 130;
      }
      record_exits();
      drain_status();
      for (const auto& c : children_) {
        if (c.running) continue;
        if (c.signaled || c.exit_code != 0) return report_failure();
        if (c.name == "supervisor") supervisor_done = true;
      }
      if (supervisor_done) break;
      if (!any_running()) return report_failure();
      show_progress(false);
    }
    show_progress(true);
    end_progress_line();
    wait_children(10.0);
    for (const auto& c : children_) {
      if (!c.running && (c.signaled || c.exit_code != 0)) return report_failure();
    }
    if (any_running()) {
      std::cerr << "constellation: processes did not leave after the run ended; stopping them" << std::endl;
      stop_all();
      return 1;
    }
    return summarize();
  }

  void add_to_summary(const std::string& key, const nlohmann::json& value) {
    const std::string path = out_dir_ + "/summary.json";
    std::ifstream in(path);
    if (!in) return;
    nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded()) return;
    j[key] = value;
    std::ofstream(path) << j.dump(2) << "\n";
  }

  int summarize() {
    const std::string path = out_dir_ + "/summary.json";
    std::ifstream in(path);
    if (!in) {
      std::cerr << "constellation: the supervisor wrote no " << path << std::endl;
      return 1;
    }
    nlohmann::json j = nlohmann::json::parse(in);
    if (j.value("status", "") != "completed") {
      std::cerr << "constellation: run " << j.value("status", "?") << ": " << j.value("reason", "")
                << std::endl;
      return 1;
    }
    if (sc_.recording.enabled) {
      try {
        j["recording"] = describe_recording(recording_path());
      } catch (const std::exception& e) {
        std::cerr << "constellation: the recording " << recording_path() << " does not read: " << e.what()
                  << std::endl;
        return 1;
      }
      std::ofstream(path) << j.dump(2) << "\n";
    }
    if (o_.plot && sc_.recording.enabled) {
      RecordingCommandOptions p;
      p.file = recording_path();
      p.out_dir = out_dir_ + "/report";
      if (plot_command(p) != 0) return 1;
    }
    if (!o_.quiet) {
      std::cout << "constellation: completed " << j["steps"] << " steps (" << j["sim_seconds"].get<double>()
                << " s simulated) in " << j["wall_seconds"].get<double>()
                << " s wall: " << std::llround(j["sim_seconds_per_wall_second"].get<double>())
                << "x real time\n"
                << "constellation: state_digest " << j["state_digest"].get<std::string>() << "\n"
                << "constellation: results in " << out_dir_ << " (summary.json, logs/)" << std::endl;
      if (sc_.recording.enabled) {
        std::cout << "constellation: recording " << recording_path() << " ("
                  << j["recording"]["messages"].get<std::uint64_t>() << " messages)" << std::endl;
      }
      if (o_.plot && sc_.recording.enabled) {
        std::cout << "constellation: report " << out_dir_ << "/report/index.html" << std::endl;
      }
    }
    return 0;
  }

  RunCommandOptions o_;
  Scenario sc_;
  std::string run_id_, out_dir_;
  fdds::GuardCondition wake_;
  Reaper reaper_;
  std::unique_ptr<dds::RunParticipant> dds_;
  fdds::DataReader* status_reader_ = nullptr;
  fdds::WaitSet waitset_;
  std::vector<ChildProcess> children_;
  std::vector<std::string> exit_order_;
  std::map<std::string, std::uint64_t> sat_step_;
  double last_wall_ = 0;
  Clock::time_point last_progress_{};
  bool progress_shown_ = false;
};

}  // namespace

void add_run_command(CLI::App& app, RunCommandOptions& o) {
  auto* cmd =
      app.add_subcommand("run", "run a scenario: one process per satellite plus environment and supervisor");
  cmd->add_option("scenario", o.scenario, "scenario YAML file")->required();
  cmd->add_option("--out", o.out_dir, "result folder (default results/<name>-<time>)");
  cmd->add_option("--duration", o.duration_s, "simulated seconds (shortens or lengthens the scenario)");
  cmd->add_option("--realtime", o.realtime,
                  "pace the run at this multiple of real time (default: as fast as possible)");
  cmd->add_option("--domain", o.domain_id, "DDS domain id (default: run.domain_id of the scenario)");
  cmd->add_option("--transport", o.transport,
                  "DDS transport: shm (default) | udp-localhost | udp (multi-host)")
      ->check(CLI::IsMember({"shm", "udp-localhost", "udp"}));
  cmd->add_option("--debug-publish-jitter-us", o.debug_jitter_us,
                  "debug: random delay up to N µs before each state publication (determinism tests)");
  cmd->add_option("--start-order", o.start_order, "process start order (determinism tests)")
      ->check(CLI::IsMember({"supervisor-first", "satellites-first"}));
  cmd->add_flag("--quiet", o.quiet, "no progress line");
  cmd->add_flag("--plot", o.plot,
                "after the run, write the report of its recording to <out>/report/index.html");
}

int run_command(const RunCommandOptions& o) {
  ScenarioOverrides ov;
  ov.duration_s = o.duration_s;
  ov.realtime_factor = o.realtime;
  ov.domain_id = o.domain_id;
  ov.debug_publish_jitter_us = o.debug_jitter_us;
  if (o.transport == "shm") ov.transport = Transport::kShm;
  if (o.transport == "udp-localhost") ov.transport = Transport::kUdpLocalhost;
  if (o.transport == "udp") ov.transport = Transport::kUdp;
  Scenario sc;
  try {
    sc = load_scenario(o.scenario, ov);
  } catch (const ScenarioError& e) {
    std::cerr << e.what() << std::endl;
    return 2;
  }
  RunCommandOptions eff = o;
  if (!eff.domain_id) eff.domain_id = sc.run.domain_id;
  Launcher launcher(eff, std::move(sc));
  return launcher.run();
}

}  // namespace cs
