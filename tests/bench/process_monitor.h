// Peak resident memory and CPU time of the processes a launcher started, sampled from /proc.
// The children are found by parent pid; VmHWM (the kernel's peak) is kept as a maximum over the samples,
// and the results are grouped by process name (satellite, environment, supervisor, recorder, launcher).
#pragma once
#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace cs::bench {

struct ProcessSample {
  std::string name;       // /proc/<pid>/comm
  long vm_hwm_kib = 0;    // max VmHWM seen (peak resident set, KiB)
  long rss_anon_kib = 0;  // max RssAnon seen (private anonymous memory, KiB)
  double cpu_s = 0;       // utime + stime at the last sample
};

struct RoleSummary {
  int processes = 0;
  long max_vm_hwm_kib = 0;  // over the processes of this role
  long max_rss_anon_kib = 0;
  double cpu_s = 0;  // sum over the processes of this role (last samples)
};

class ProcessMonitor {
 public:
  // Watches the children of `parent` (and `parent` itself, under the name "launcher").
  ProcessMonitor(pid_t parent, double rate_hz);
  ~ProcessMonitor();
  ProcessMonitor(const ProcessMonitor&) = delete;
  ProcessMonitor& operator=(const ProcessMonitor&) = delete;

  void stop();
  std::map<std::string, RoleSummary> summary() const;
  long samples_taken() const { return ticks_; }
  // CPU seconds per role as sampled at the last tick at most `seconds` after the monitor started (a process
  // that has exited keeps its last sample). Empty before the first tick.
  std::map<std::string, double> cpu_by_role_at(double seconds) const;

 private:
  void loop();
  void scan_for_children();
  bool sample(pid_t pid, ProcessSample& s, bool is_launcher);

  pid_t parent_;
  double period_s_;
  std::atomic<bool> stop_{false};
  std::atomic<long> ticks_{0};
  mutable std::mutex m_;
  std::map<pid_t, ProcessSample> procs_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::vector<std::pair<double, std::map<std::string, double>>> cpu_history_;  // (s since start, per role)
  std::thread thread_;
};

}  // namespace cs::bench
