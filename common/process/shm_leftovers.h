// Fast DDS shared-memory ports a killed process leaves in /dev/shm (issue 7, "no shared-memory segment is
// left behind"). `fastdds shm clean` removes the data segments of dead processes but, measured with 2.9.1,
// not the port segments (fastrtps_port<N>, sem.fastrtps_port<N>_mutex) of a participant killed with -9.
// A port of DDS domain d is numbered 7400 + 250 d + offset (offset < 250, the RTPS port mapping); once no
// live process maps it, nothing can use it again and it is removed.
#pragma once
#include <sys/types.h>

#include <set>
#include <string>
#include <vector>

namespace cs {

// Files under /dev/shm that a live process maps or holds open (/proc/*/maps, /proc/*/fd), or that the given
// processes map.
std::set<std::string> mapped_shm_files();
std::set<std::string> shm_files_mapped_by(const std::vector<pid_t>& pids);

// Files in use: `mapped` plus the companions (sem.<port>_mutex, <port>_sl, <port>_el) of every port segment
// in it. Fast DDS opens a port's mutex only while it opens the port, so a live port's mutex is mapped by
// nobody most of the time and must not be taken for a leftover.
std::set<std::string> with_port_companions(const std::set<std::string>& mapped);

// Removes the port files of one domain that are not in use (with_port_companions of the mapped files) from
// `dir` (default /dev/shm), and the lock files (fastrtps_<id>_el) whose data segment is gone, which the clean
// leaves too; returns the names removed.
std::vector<std::string> remove_unmapped_shm_ports(int domain_id, const std::string& dir = "/dev/shm");

}  // namespace cs
