// Test helper: runs the `constellation` CLI as a child process with its output in a file, and finds the
// processes a launcher started (by parent pid) so that tests can kill one and check that none is left.
#pragma once
#include <sys/types.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cs::test {

struct CliRun {
  pid_t pid = -1;
  std::string output_path;
  int exit_code = -1;  // after wait()
  bool signaled = false;
  double seconds = 0;  // from start to exit
};

CliRun start_cli(const std::vector<std::string>& args, const std::string& output_path);
// Starts one of the project's executables (satellite, environment, ...) of the build with these arguments.
CliRun start_program(const std::string& program, const std::vector<std::string>& args,
                     const std::string& output_path);
// Waits for the child to exit (at most timeout_s; kills it after that and fails).
void wait_cli(CliRun& run, double timeout_s);
CliRun run_cli(const std::vector<std::string>& args, const std::string& output_path, double timeout_s = 120);

// Stops a launcher a test leaves behind (an ASSERT returning early): SIGTERM (it stops its processes), then
// SIGKILL after 10 s — else it would go on, orphaned, on the test's DDS domain and disturb the next test.
struct CliStopper {
  CliRun& run;
  ~CliStopper();
};

std::string read_file(const std::string& path);
nlohmann::json read_json(const std::string& path);
std::string temp_dir(const std::string& name);

std::vector<pid_t> children_of(pid_t parent);
// Waits (at most 10 s) until the launcher has started n processes; returns its children.
std::vector<pid_t> wait_for_children(pid_t launcher, std::size_t n);
std::string process_name(pid_t pid);
bool alive(pid_t pid);
// CPU time (user + system) a process has used so far, from /proc/<pid>/stat; -1 when it is gone.
double cpu_seconds(pid_t pid);

}  // namespace cs::test
