// remove_unmapped_shm_ports (common/process/shm_leftovers.h): exactly the port files of the given domain
// that no process uses (maps, or maps the port of) are removed, and lock files of data segments already gone;
// other domains' ports, live data segments with their locks, and other files stay.
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "process/shm_leftovers.h"

namespace cs {
namespace {

TEST(ShmLeftovers, RemovesOnlyThisDomainsUnmappedPorts) {
  const auto dir = std::filesystem::temp_directory_path() / ("cs-shm-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const int domain = 161;  // ports 47650 .. 47899
  for (const char* f :
       {"fastrtps_port47660", "sem.fastrtps_port47660_mutex", "fastrtps_port47899", "fastrtps_port47900",
        "sem.fastrtps_port47900_mutex", "fastrtps_0123456789abcdef", "fastrtps_port47649", "unrelated",
        "fastrtps_0123456789abcdef_el", "fastrtps_fedcba9876543210_el"}) {
    std::ofstream(dir / f) << "x";
    std::filesystem::last_write_time(
        dir / f, std::filesystem::file_time_type::clock::now() - std::chrono::seconds(10));
  }
  std::ofstream(dir / "fastrtps_1111111111111111_el") << "x";  // brand new: a participant being created
  auto removed = remove_unmapped_shm_ports(domain, dir.string());
  std::sort(removed.begin(), removed.end());
  EXPECT_EQ(removed, (std::vector<std::string>{"fastrtps_fedcba9876543210_el", "fastrtps_port47660",
                                               "fastrtps_port47899", "sem.fastrtps_port47660_mutex"}));
  for (const char* f :
       {"fastrtps_port47900", "sem.fastrtps_port47900_mutex", "fastrtps_0123456789abcdef",
        "fastrtps_port47649", "unrelated", "fastrtps_0123456789abcdef_el", "fastrtps_1111111111111111_el"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  std::filesystem::remove_all(dir);
}

TEST(ShmLeftovers, AMappedSegmentIsSeenAndKept) {
  const std::string name = "fastrtps_port" + std::to_string(7400 + 250 * 230 + 100);  // domain 230
  const int fd = ::shm_open(("/" + name).c_str(), O_CREAT | O_RDWR, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, 4096), 0);
  void* p = ::mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ASSERT_NE(p, MAP_FAILED);
  // Its mutex, which Fast DDS maps only while opening the port: in use as long as the port is.
  const std::string mutex = "sem." + name + "_mutex";
  std::ofstream("/dev/shm/" + mutex) << "x";
  EXPECT_TRUE(mapped_shm_files().count(name));
  EXPECT_FALSE(mapped_shm_files().count(mutex));
  EXPECT_TRUE(with_port_companions(mapped_shm_files()).count(mutex));
  EXPECT_TRUE(remove_unmapped_shm_ports(230).empty());
  ::munmap(p, 4096);
  ::close(fd);
  auto removed = remove_unmapped_shm_ports(230);
  std::sort(removed.begin(), removed.end());
  EXPECT_EQ(removed, (std::vector<std::string>{name, mutex}));
}

}  // namespace
}  // namespace cs
