#pragma once
// /dev/shm bookkeeping. Fast DDS leaves its segments, port files, semaphores and data-sharing
// pools behind when a process dies without deleting its participant (kill -9, a crash). A file
// that a dead process had mapped and no living process maps any more is garbage.

#include <sys/types.h>

#include <set>
#include <string>

namespace argus::launch {

/// The /dev/shm files process `pid` has mapped now (empty if it is gone).
[[nodiscard]] std::set<std::string> mapped_shm_files(pid_t pid);

/// The /dev/shm files any process of this host (but `except`, if not 0) has mapped now.
[[nodiscard]] std::set<std::string> shm_files_in_use(pid_t except = 0);

/// Removes those of `candidates` that still exist and no process (but `except`) maps.
/// Returns them. A launcher passes its own pid once its participants are deleted: Fast DDS
/// keeps other participants' segments mapped in a process-wide cache until exit.
std::set<std::string> remove_unused_shm_files(const std::set<std::string>& candidates,
                                              pid_t except = 0);

}  // namespace argus::launch
