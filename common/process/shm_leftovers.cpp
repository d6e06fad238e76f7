// Leftover Fast DDS shared-memory ports of a domain — see shm_leftovers.h.
#include "process/shm_leftovers.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>

namespace cs {

namespace {
// Adds the /dev/shm files one /proc/<pid>/maps names.
void add_mapped(const std::filesystem::path& maps_file, std::set<std::string>& out) {
  std::ifstream maps(maps_file);
  std::string line;
  while (std::getline(maps, line)) {
    const auto at = line.find("/dev/shm/");
    if (at == std::string::npos) continue;
    std::string name = line.substr(at + 9);
    if (const auto sp = name.find(' '); sp != std::string::npos) name.resize(sp);  // " (deleted)"
    out.insert(name);
  }
}
// Adds the /dev/shm files a process holds open (a descriptor kept without a mapping still uses the file).
void add_open(const std::filesystem::path& fd_dir, std::set<std::string>& out) {
  std::error_code ec;
  for (const auto& fd : std::filesystem::directory_iterator(fd_dir, ec)) {
    const std::string target = std::filesystem::read_symlink(fd.path(), ec).string();
    if (!ec && target.rfind("/dev/shm/", 0) == 0) out.insert(target.substr(9));
  }
}
}  // namespace

std::set<std::string> mapped_shm_files() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    add_mapped(e.path() / "maps", out);
    add_open(e.path() / "fd", out);
  }
  return out;
}

std::set<std::string> shm_files_mapped_by(const std::vector<pid_t>& pids) {
  std::set<std::string> out;
  for (pid_t p : pids) add_mapped("/proc/" + std::to_string(p) + "/maps", out);
  return out;
}

namespace {
// A data segment's lock file whose segment is gone (`fastdds shm clean` removed it) and that is not brand
// new (a participant being created makes the lock an instant before the segment).
bool orphan(const std::filesystem::path& lock, const std::string& segment) {
  std::error_code ec;
  if (std::filesystem::exists(lock.parent_path() / segment, ec)) return false;
  const auto age = std::filesystem::file_time_type::clock::now() - std::filesystem::last_write_time(lock, ec);
  return !ec && age > std::chrono::seconds(1);
}
}  // namespace

namespace {
const std::regex& port_file() {
  static const std::regex r(R"((?:sem\.)?fastrtps_port(\d+)(?:_mutex|_sl|_el)?)");
  return r;
}
}  // namespace

std::set<std::string> with_port_companions(const std::set<std::string>& mapped) {
  std::set<std::string> out = mapped;
  for (const auto& f : mapped) {
    std::smatch m;
    if (!std::regex_match(f, m, port_file())) continue;
    const std::string port = "fastrtps_port" + m[1].str();
    out.insert({port, "sem." + port + "_mutex", port + "_sl", port + "_el"});
  }
  return out;
}

std::vector<std::string> remove_unmapped_shm_ports(int domain_id, const std::string& dir) {
  const long first = 7400 + 250L * domain_id;
  static const std::regex orphan_lock(R"((fastrtps_[0-9a-f]{16})_el)");
  const std::set<std::string> in_use = with_port_companions(mapped_shm_files());
  std::vector<std::string> removed;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    std::smatch m;
    if (std::regex_match(name, m, orphan_lock) && orphan(e.path(), m[1].str())) {
      if (std::filesystem::remove(e.path(), ec)) removed.push_back(name);
      continue;
    }
    if (!std::regex_match(name, m, port_file())) continue;
    const long port = std::stol(m[1].str());
    if (port < first || port >= first + 250 || in_use.count(name)) continue;
    if (std::filesystem::remove(e.path(), ec)) removed.push_back(name);
  }
  return removed;
}

}  // namespace cs
