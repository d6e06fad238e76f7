// Runs Debian's /usr/bin/openssl (or any program) directly by fork/exec with an argv vector — no shell — and
// captures its output; a failure becomes a std::runtime_error naming the command and quoting its stderr.
#pragma once
#include <string>
#include <vector>

namespace cs::security {

inline constexpr const char* kOpenssl = "/usr/bin/openssl";

struct CommandResult {
  int exit_code = -1;  // the exit status, or 128 + signal when it was killed
  std::string out;     // stdout
  std::string err;     // stderr
};

// Runs argv[0] (an absolute path) with argv; stdin is /dev/null. Throws only when the program cannot be
// started.
CommandResult run_program(const std::vector<std::string>& argv);

// Runs `/usr/bin/openssl args...` and returns its stdout; throws std::runtime_error("openssl failed (exit N):
// <command>: <stderr>") unless it exits 0.
std::string run_openssl(const std::vector<std::string>& args);

// Runs several independent openssl commands, up to max_parallel at a time (0: the number of CPUs, at least
// 2); throws the error of the first failed one (in the order given) after all have finished.
void run_openssl_all(const std::vector<std::vector<std::string>>& commands, unsigned max_parallel = 0);

// The command as one line, arguments with spaces or quotes in single quotes (for messages only).
std::string command_line(const std::vector<std::string>& argv);

}  // namespace cs::security
