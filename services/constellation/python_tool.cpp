// Finding and running the shipped Python tools — see python_tool.h.
#include "python_tool.h"

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace cs {
namespace fs = std::filesystem;

std::string find_python_tool(const char* env_var, const std::string& file_name,
                             const std::string& source_path) {
  if (const char* env = std::getenv(env_var)) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/constellation" / file_name;
    if (fs::exists(installed)) return installed.string();
  }
  return source_path;
}

int run_python_tool(const std::string& script, const std::vector<std::string>& args) {
  std::vector<std::string> all{"/usr/bin/python3", script};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid == 0) {
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    execv(argv[0], argv.data());
    std::perror("constellation: cannot run /usr/bin/python3");
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace cs
