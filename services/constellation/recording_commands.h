// Subcommands that read a recording: info, export, digest, replay, plot, schedule.
#pragma once
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "tool_transport.h"

namespace cs {

struct RecordingCommandOptions {
  std::string file;
  std::string csv_dir;              // export
  std::vector<std::string> topics;  // export, replay: only these (default all)
  std::string out_dir;              // plot
  double rate = 1.0;                // replay: simulated seconds per wall second (0 = as fast as possible)
  bool stepwise = false;            // replay: one step at a time, each acknowledged before the next
  int domain_id = 0;                // replay
  ToolTransportOptions transport;   // replay
  std::string run_id;               // replay: partition "cs.<run_id>" (default: the recorded run's)
  int wait_readers_s = 0;           // replay: wait up to this long for a reader before publishing
};

void add_recording_commands(CLI::App& app, RecordingCommandOptions& o);
// Runs the recording subcommand that was parsed; returns its exit code, or -1 when none was.
int run_recording_command(const CLI::App& app, const RecordingCommandOptions& o);

int info_command(const RecordingCommandOptions& o);
int export_command(const RecordingCommandOptions& o);
int digest_command(const RecordingCommandOptions& o);
int replay_command(const RecordingCommandOptions& o);
int plot_command(const RecordingCommandOptions& o);
int schedule_command(const RecordingCommandOptions& o);

}  // namespace cs
