// The Python tools the `constellation` commands hand work to (the sweeps, the studies, the plots): finding
// the script and running it with Debian's /usr/bin/python3 (where python3-matplotlib lives).
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace cs {

// $env_var if set, else share/constellation/<file_name> beside the installed executable, else source_path.
std::string find_python_tool(const char* env_var, const std::string& file_name,
                             const std::string& source_path);

// find_python_tool, and a message naming `what` on stderr when the script is not there (nullopt then).
std::optional<std::string> require_python_tool(const char* env_var, const std::string& file_name,
                                               const std::string& source_path, const std::string& what);

// The path of this executable ("" if unknown): the tools run `constellation run` through it.
std::string this_executable();

// Runs /usr/bin/python3 SCRIPT ARGS... and waits for it. main() blocks SIGINT/SIGTERM/SIGHUP for its own
// threads; the child gets them unblocked, so Ctrl-C reaches the script (which stops its own runs). Returns
// the script's exit status (127 when it cannot start, 1 when it was killed by a signal).
int run_python_tool(const std::string& script, const std::vector<std::string>& args);

}  // namespace cs
