// /proc sampling of a launcher's children: VmHWM and RssAnon from status, utime + stime from stat.
#include "process_monitor.h"

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

namespace cs::bench {

namespace {

bool read_text(const std::string& path, std::string& out) {
  std::ifstream in(path);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  out = s.str();
  return true;
}

// Fields of /proc/<pid>/stat after the parenthesised comm (which may contain spaces): index 0 is the state.
bool stat_fields(pid_t pid, std::string& comm, std::vector<std::string>& fields) {
  std::string text;
  if (!read_text("/proc/" + std::to_string(pid) + "/stat", text)) return false;
  const auto open = text.find('(');
  const auto close = text.rfind(')');
  if (open == std::string::npos || close == std::string::npos || close < open) return false;
  comm = text.substr(open + 1, close - open - 1);
  std::istringstream in(text.substr(close + 1));
  fields.clear();
  std::string f;
  while (in >> f) fields.push_back(f);
  return fields.size() > 13;
}

long status_kib(const std::string& status, const char* key) {
  const auto pos = status.find(key);
  if (pos == std::string::npos) return 0;
  return std::strtol(status.c_str() + pos + std::strlen(key), nullptr, 10);
}

}  // namespace

ProcessMonitor::ProcessMonitor(pid_t parent, double rate_hz) : parent_(parent), period_s_(1.0 / rate_hz) {
  thread_ = std::thread([this] { loop(); });
}

ProcessMonitor::~ProcessMonitor() { stop(); }

void ProcessMonitor::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

bool ProcessMonitor::sample(pid_t pid, ProcessSample& s, bool is_launcher) {
  std::vector<std::string> f;
  std::string comm;
  if (!stat_fields(pid, comm, f)) return false;
  // A zombie's status no longer has the memory lines; keep what was seen before.
  if (f[0] == "Z") return false;
  std::string status;
  if (!read_text("/proc/" + std::to_string(pid) + "/status", status)) return false;
  const std::string name = is_launcher ? "launcher" : comm;
  if (name != s.name) {
    // First sight, or the child has exec'd since (between fork and exec it is still a copy of the launcher).
    s = ProcessSample{};
    s.name = name;
  }
  static const double tick = static_cast<double>(::sysconf(_SC_CLK_TCK));
  s.cpu_s = static_cast<double>(std::atol(f[11].c_str()) + std::atol(f[12].c_str())) / tick;
  s.vm_hwm_kib = std::max(s.vm_hwm_kib, status_kib(status, "VmHWM:"));
  s.rss_anon_kib = std::max(s.rss_anon_kib, status_kib(status, "RssAnon:"));
  return true;
}

void ProcessMonitor::scan_for_children() {
  DIR* d = ::opendir("/proc");
  if (d == nullptr) return;
  std::vector<std::string> f;
  while (dirent* e = ::readdir(d)) {
    char* end = nullptr;
    const long pid = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end != '\0' || pid <= 0) continue;
    {
      std::lock_guard<std::mutex> lock(m_);
      if (procs_.count(static_cast<pid_t>(pid))) continue;
    }
    std::string comm;
    if (!stat_fields(static_cast<pid_t>(pid), comm, f)) continue;
    if (std::atol(f[1].c_str()) != parent_) continue;  // f[1] is the ppid
    ProcessSample s;
    if (sample(static_cast<pid_t>(pid), s, false)) {
      std::lock_guard<std::mutex> lock(m_);
      procs_[static_cast<pid_t>(pid)] = s;
    }
  }
  ::closedir(d);
}

void ProcessMonitor::loop() {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s_));
  auto next = Clock::now();
  auto last_full_scan = Clock::time_point{};
  std::size_t children_seen = 0;
  ProcessSample launcher;
  while (!stop_) {
    // Full /proc scans while children are still appearing, then once a second; known pids at every tick.
    const auto now = Clock::now();
    if (children_seen == 0 || now - last_full_scan > std::chrono::seconds(1) || ticks_ < 40) {
      const std::size_t before = children_seen;
      scan_for_children();
      {
        std::lock_guard<std::mutex> lock(m_);
        children_seen = procs_.size();
      }
      if (children_seen == before) last_full_scan = now;
    }
    std::vector<pid_t> pids;
    {
      std::lock_guard<std::mutex> lock(m_);
      for (const auto& [pid, s] : procs_) {
        if (pid > 0) pids.push_back(pid);
      }
    }
    for (pid_t pid : pids) {
      ProcessSample s;
      {
        std::lock_guard<std::mutex> lock(m_);
        s = procs_[pid];
      }
      if (sample(pid, s, false)) {
        std::lock_guard<std::mutex> lock(m_);
        procs_[pid] = s;
      }
    }
    if (sample(parent_, launcher, true)) {
      std::lock_guard<std::mutex> lock(m_);
      procs_[-1] = launcher;  // the launcher itself, under a key no child can have
    }
    {
      std::lock_guard<std::mutex> lock(m_);
      std::map<std::string, double> cpu;
      for (const auto& [pid, s] : procs_) cpu[s.name] += s.cpu_s;
      cpu_history_.emplace_back(std::chrono::duration<double>(Clock::now() - start_).count(), std::move(cpu));
    }
    ++ticks_;
    next += period;
    std::this_thread::sleep_until(next);
  }
}

std::map<std::string, RoleSummary> ProcessMonitor::summary() const {
  std::lock_guard<std::mutex> lock(m_);
  std::map<std::string, RoleSummary> out;
  for (const auto& [pid, s] : procs_) {
    RoleSummary& r = out[s.name];
    ++r.processes;
    r.max_vm_hwm_kib = std::max(r.max_vm_hwm_kib, s.vm_hwm_kib);
    r.max_rss_anon_kib = std::max(r.max_rss_anon_kib, s.rss_anon_kib);
    r.cpu_s += s.cpu_s;
  }
  return out;
}

std::map<std::string, double> ProcessMonitor::cpu_by_role_at(double seconds) const {
  std::lock_guard<std::mutex> lock(m_);
  const auto it = std::upper_bound(cpu_history_.begin(), cpu_history_.end(), seconds,
                                   [](double t, const auto& entry) { return t < entry.first; });
  if (it == cpu_history_.begin()) return {};
  return std::prev(it)->second;
}

}  // namespace cs::bench
