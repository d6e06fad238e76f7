// The per-step timing probe: a DDS reader of a run's satellite states, in a child process of the benchmark.
// It is the benchmark re-executed with --probe, so that a transport failure under load cannot take the
// benchmark down. For every step it keeps the latest source timestamp and arrival time over the satellites.
#pragma once
#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace cs::bench {

struct StepRecord {
  std::uint32_t count = 0;             // satellites whose state of this step arrived
  std::int64_t latest_source_ns = 0;   // latest writer timestamp (system clock) over those satellites
  std::int64_t latest_arrival_ns = 0;  // latest arrival in the probe (system clock)
};

struct StepTimes {
  bool ok = false;  // the probe process ran and reported
  std::string error;
  std::vector<double>
      source_dt_s;  // t(k) - t(k-1), t = latest source timestamp of step k over all satellites
  std::vector<double> arrival_dt_s;  // the same with the arrival times in the probe
  std::uint64_t complete_steps = 0;  // steps whose state arrived from every satellite
  std::uint64_t samples = 0;
  int matched_writers = 0;  // writers matched over the run (total count)
};

struct ProbeOptions {
  int domain_id = 0;
  std::string partition;  // e.g. "cs.<hex launcher pid>-*", which matches the run's partition "cs.<run id>"
  int satellites = 1;
  std::uint64_t steps = 0;
  std::string out_path;  // where the child writes its records
};

// The child's main: reads until its stdin closes, then writes the records to out_path.
int run_probe_child(const ProbeOptions& o);

// The parent's side.
class ProbeProcess {
 public:
  ProbeProcess(const std::string& self_exe, const ProbeOptions& o);  // returns when the reader exists
  ~ProbeProcess();
  ProbeProcess(const ProbeProcess&) = delete;
  ProbeProcess& operator=(const ProbeProcess&) = delete;
  StepTimes finish();  // tells the child to stop, waits for it and reads its records

 private:
  ProbeOptions o_;
  pid_t pid_ = -1;
  int ctl_fd_ = -1;  // the child's stdin; closing it ends the child
  bool reaped_ = false;
  int wait_child(double seconds);
};

}  // namespace cs::bench
