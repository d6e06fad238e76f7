// Child-process helpers of the integration tests (fork/exec, /proc scanning).
#include "cli_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

namespace cs::test {
namespace fs = std::filesystem;

CliRun start_cli(const std::vector<std::string>& args, const std::string& output_path) {
  return start_program("constellation", args, output_path);
}

CliRun start_program(const std::string& program, const std::vector<std::string>& args,
                     const std::string& output_path) {
  std::vector<std::string> argv{std::string(CS_BIN_DIR) + "/" + program};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargs;
  for (auto& a : argv) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  CliRun r;
  r.output_path = output_path;
  r.pid = fork();
  if (r.pid == 0) {
    int fd = open(output_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execv(cargs[0], cargs.data());
    _exit(127);
  }
  return r;
}

void wait_cli(CliRun& r, double timeout_s) {
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    int status = 0;
    pid_t p = waitpid(r.pid, &status, WNOHANG);
    if (p == r.pid) {
      r.signaled = WIFSIGNALED(status);
      r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      break;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout_s) {
      kill(r.pid, SIGKILL);
      waitpid(r.pid, &status, 0);
      r.signaled = true;
      ADD_FAILURE() << "constellation did not exit within " << timeout_s << " s; output:\n"
                    << read_file(r.output_path);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // test harness polling, not simulator code
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

CliStopper::~CliStopper() {
  if (run.pid <= 0 || run.exit_code != -1 || run.signaled) return;
  int status = 0;
  if (waitpid(run.pid, &status, WNOHANG) == run.pid) return;
  kill(run.pid, SIGTERM);
  for (int i = 0; i < 500 && waitpid(run.pid, &status, WNOHANG) != run.pid; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // test harness polling
  if (kill(run.pid, 0) == 0) {
    kill(run.pid, SIGKILL);
    waitpid(run.pid, &status, 0);
  }
}

CliRun run_cli(const std::vector<std::string>& args, const std::string& output_path, double timeout_s) {
  CliRun r = start_cli(args, output_path);
  wait_cli(r, timeout_s);
  return r;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string temp_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("cs-it-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string n = e.path().filename().string();
    if (n.empty() || !std::isdigit(static_cast<unsigned char>(n[0]))) continue;
    std::ifstream st(e.path() / "stat");
    std::string line;
    if (!std::getline(st, line)) continue;
    // pid (comm) state ppid ...
    auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state;
    pid_t ppid;
    rest >> state >> ppid;
    if (ppid == parent) out.push_back(static_cast<pid_t>(std::stoi(n)));
  }
  return out;
}

std::string process_name(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/comm");
  std::string s;
  std::getline(in, s);
  return s;
}

double cpu_seconds(pid_t pid) {
  std::ifstream st("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(st, line)) return -1;
  const auto close = line.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15; ++i) {  // fields 3 (state) .. 15 (stime) of proc(5)
    rest >> field;
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

bool alive(pid_t pid) {
  std::ifstream st("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(st, line)) return false;
  auto close = line.rfind(')');
  return close != std::string::npos && line.size() > close + 2 && line[close + 2] != 'Z';
}

std::vector<pid_t> wait_for_children(pid_t launcher, std::size_t n) {
  for (int i = 0; i < 200; ++i) {
    auto c = children_of(launcher);
    if (c.size() >= n) return c;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return children_of(launcher);
}

}  // namespace cs::test
