// Child processes of the launcher: started with their own log file, in their own process group, and told to
// terminate when the launcher dies (PR_SET_PDEATHSIG), so that no process is ever left behind.
#pragma once
#include <sys/types.h>
#include <string>
#include <vector>

namespace cs {

struct ChildProcess {
  std::string name;      // e.g. "satellite/sat-1"
  std::string log_path;  // stdout and stderr go here
  pid_t pid = -1;
  bool running = false;
  int exit_code = -1;  // valid when !running and !signaled
  bool signaled = false;
  int signal = 0;
  int stop_signal = 15;               // what asks it to stop (SIGTERM; SIGINT for fast-discovery-server)
  bool infrastructure = false;        // serves the run (discovery server) rather than takes part in it
  std::string describe_exit() const;  // "exited with code 1" / "was killed by signal 9 (Killed)"
};

// Starts argv[0] (a path, or a program found on PATH) with arguments; throws std::runtime_error when it
// cannot. stop_signal is also the signal it gets when the launcher dies.
ChildProcess spawn_child(const std::string& name, const std::vector<std::string>& argv,
                         const std::string& log_path, int stop_signal = 15);

// Last n lines of a text file (for error reports).
std::string tail_lines(const std::string& path, int n);

}  // namespace cs
