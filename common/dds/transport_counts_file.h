// The counts file of a process that counts its transports (dds/transport_counters.h): <dir>/<pid>.json
// with the executable, its command line, the counts per transport and their sum, and the summary of the
// counts sampled on the system clock at most every 20 ms while messages flow (taken by the counting
// transport itself: no thread; without traffic the counts stay put), from which a reader takes the counts
// of any interval (the benchmark: the stepping alone). Written at exit (return from main or exit()) and
// whenever a counting transport closes; not after kill -9. Also the reading side, for the benchmark.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dds/transport_counters.h"

namespace cs::dds {

struct CountsSample {
  std::int64_t t_ns = 0;  // system clock, ns since the epoch
  CountsSummary counts{};
};

struct ProcessTransportCounts {
  int pid = 0;
  std::string executable;  // basename of /proc/self/exe: "satellite", "constellation", ...
  std::vector<std::string> command_line;
  std::string written;  // why the file was written last: "exit" or "transport closed"
  std::map<std::string, TransportCounts> transports;
  TransportCounts total;
  std::vector<CountsSample> series;  // in time order, the last one taken when the file was written

  // The summary at T (system clock ns), linearly between the samples around it; before the first sample
  // the first one, after the last one the last one.
  CountsSummary at(std::int64_t t_ns) const;
};

// Once per process (counted() calls it): the first sample, and the file written at exit.
void start_transport_counts_file(const std::string& dir);
// After each message counted: a sample when 20 ms have passed since the last one (then 40 ms, ... once the
// series is full and halved).
void sample_transport_counts_if_due();
// Writes the file now (nothing before start_transport_counts_file); REASON goes into "written".
void write_transport_counts_file(const char* reason);

// Every counts file in DIR (files that cannot be read are left out).
std::vector<ProcessTransportCounts> read_transport_counts(const std::string& dir);

}  // namespace cs::dds
