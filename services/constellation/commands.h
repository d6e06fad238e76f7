// Subcommands of the `constellation` CLI.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "tool_transport.h"

namespace cs {

struct RunCommandOptions {
  std::string scenario;
  std::string out_dir;
  std::optional<double> duration_s;
  std::optional<double> realtime;
  std::optional<int> domain_id;
  std::string transport;
  std::optional<std::string> interface;
  std::optional<std::string> discovery_server;
  bool no_shared_memory = false;
  bool secure = false;
  bool restart_on_failure = false;  // restart a dead satellite from its checkpoint journal
  std::string hosts_file;           // --hosts: where the processes go (docs/deployment.md)
  bool print_commands = false;      // with --hosts: print each host's commands instead of starting them
  std::optional<int> debug_jitter_us;
  bool quiet = false;
  bool plot = false;  // write the report (PNG + index.html) of the recording into <out>/report
  std::string start_order = "supervisor-first";  // or "satellites-first" (determinism tests)
};

void add_run_command(CLI::App& app, RunCommandOptions& o);
int run_command(const RunCommandOptions& o);

void add_validate_command(CLI::App& app, std::string& scenario);
int validate_command(const std::string& scenario);

struct InjectCommandOptions {
  std::string sat_id;
  int wheel = 0;
  std::string mode;
  std::optional<double> at_s;  // absent: --now
  bool now = false;
  double magnitude = 0;
  int domain_id = 0;
  ToolTransportOptions transport;
  std::string run_id;  // empty: the one run found on the domain
  double timeout_s = 10;
};

void add_inject_command(CLI::App& app, InjectCommandOptions& o);
int inject_command(const InjectCommandOptions& o);

struct SweepCommandOptions {
  std::string scenario;
  std::string out_dir;
  int jobs = 2;
  double at_s = 300;
  std::string mode = "off";
  std::string cases;  // empty: all 11
  int domain_base = 100;
};

void add_sweep_command(CLI::App& app, SweepCommandOptions& o);

struct StudyCommandOptions {
  std::string scenario;
  std::string out_dir;
  double density_kg_m3 = 0;  // 0: the scenario's constant density, else 1e-11
  int grid_points = 33;
  double r_min = 1e12, r_max = 1e16;
  std::vector<double> sigma;  // empty: [AERO]'s σ
  bool sigma_sweep = false;
};

void add_study_command(CLI::App& app, StudyCommandOptions& o);
int study_command(const StudyCommandOptions& o);
int sweep_command(const SweepCommandOptions& o);

// `study density` ([AERO] 3.3, Fig. 21; density_study_command.cpp): runs
// tools/sweep/density_mismatch_study.py.
struct DensityStudyCommandOptions {
  std::string scenario;
  std::string out_dir;
  std::string densities;  // empty: the script's default list
  int jobs = 2;
  std::optional<double> duration_s;
  int domain_base = 120;
  std::optional<double> reference_kg_m3;  // absent: 1e-11
  std::string linear_scenario;            // the J0 case; empty: J0 at the reference density
  std::optional<double> orbit_period_s;
  std::optional<double> timeout_s;
  std::optional<double> stall_timeout_s;
  bool delete_recordings = false;
  bool analyse_only = false;
  CLI::App* command = nullptr;  // set by add_density_study_command
};

// Adds `density` to the `study` subcommand: call after add_study_command.
void add_density_study_command(CLI::App& app, DensityStudyCommandOptions& o);
bool density_study_requested(const DensityStudyCommandOptions& o);
int density_study_command(const DensityStudyCommandOptions& o);

}  // namespace cs
