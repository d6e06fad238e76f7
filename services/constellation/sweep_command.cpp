// `constellation sweep SCENARIO --out DIR [--jobs N] [--at T] [--mode off|stuck] [--cases a,b,…]`: the
// [WHEELS] wheel-failure sweep — every single and two-wheel failure of the scenario's first satellite run as
// parallel `constellation run` processes, then the tables and plots of docs/adcs-results.md. The work is done
// by tools/sweep/wheel_failure_sweep.py (Debian's numpy/matplotlib through /usr/bin/python3); this command
// finds the script and hands it this executable.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"

namespace cs {
namespace fs = std::filesystem;

namespace {

// $CS_SWEEP_SCRIPT, else beside the installed executable, else in the source tree.
std::string sweep_script() {
  if (const char* env = std::getenv("CS_SWEEP_SCRIPT")) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/constellation/wheel_failure_sweep.py";
    if (fs::exists(installed)) return installed.string();
  }
  return CS_SWEEP_SCRIPT;
}

}  // namespace

void add_sweep_command(CLI::App& app, SweepCommandOptions& o) {
  CLI::App* c = app.add_subcommand(
      "sweep", "the [WHEELS] wheel-failure sweep: every single and two-wheel failure as parallel runs");
  c->footer(
      "Runs the scenario 11 times (nominal, wheels 1..4 failed alone, the six pairs), --jobs at a time on "
      "DDS "
      "domains --domain-base + i, and writes DIR/table.md (the paper's Tables 1-2 format), table.csv, "
      "summary.json and plots. See docs/adcs-results.md.");
  c->add_option("scenario", o.scenario, "scenario with a wheel cluster and an ADCS")->required();
  c->add_option("--out", o.out_dir, "result folder")->required();
  c->add_option("--jobs", o.jobs, "runs at a time")->capture_default_str();
  c->add_option("--at", o.at_s, "failure time, s")->capture_default_str();
  c->add_option("--mode", o.mode, "failure mode")
      ->check(CLI::IsMember({"off", "stuck"}))
      ->capture_default_str();
  c->add_option("--cases", o.cases, "comma-separated subset of the cases (e.g. nominal,fail-1-2)");
  c->add_option("--domain-base", o.domain_base, "DDS domain of the first case")->capture_default_str();
}

int sweep_command(const SweepCommandOptions& o) {
  const std::string script = sweep_script();
  if (!fs::exists(script)) {
    std::cerr << "constellation: the sweep script " << script << " is missing" << std::endl;
    return 1;
  }
  std::error_code ec;
  const std::string self = fs::read_symlink("/proc/self/exe", ec).string();
  std::vector<std::string> args{"/usr/bin/python3",
                                script,
                                o.scenario,
                                "--out",
                                o.out_dir,
                                "--jobs",
                                std::to_string(o.jobs),
                                "--at",
                                std::to_string(o.at_s),
                                "--mode",
                                o.mode,
                                "--domain-base",
                                std::to_string(o.domain_base)};
  if (!ec) args.insert(args.end(), {"--constellation", self});
  if (!o.cases.empty()) args.insert(args.end(), {"--cases", o.cases});
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    std::perror("constellation: cannot run /usr/bin/python3");
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace cs
