#include "common/launch/shm_files.hpp"

#include <filesystem>
#include <fstream>

namespace argus::launch {
namespace fs = std::filesystem;

std::set<std::string> mapped_shm_files(pid_t pid) {
  std::set<std::string> files;
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto pos = line.find("/dev/shm/");
    if (pos == std::string::npos) continue;
    std::string path = line.substr(pos);
    if (const auto del = path.find(" (deleted)"); del != std::string::npos) path.resize(del);
    files.insert(path);
  }
  return files;
}

std::set<std::string> shm_files_in_use(pid_t except) {
  std::set<std::string> all;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const auto pid = static_cast<pid_t>(std::stol(name));
    if (pid == except) continue;
    const auto files = mapped_shm_files(pid);
    all.insert(files.begin(), files.end());
  }
  return all;
}

std::set<std::string> remove_unused_shm_files(const std::set<std::string>& candidates,
                                              pid_t except) {
  std::set<std::string> removed;
  if (candidates.empty()) return removed;
  const auto in_use = shm_files_in_use(except);
  auto remove = [&](const std::string& f) {
    std::error_code ec;
    if (in_use.count(f) == 0 && fs::remove(f, ec)) removed.insert(f);
  };
  for (const auto& f : candidates) {
    if (in_use.count(f) != 0) continue;
    remove(f);
    // Fast DDS' companions of a segment or port file, opened but never mapped: the "_el"
    // lock file and, for a port, its named semaphore. Garbage once their file is unused.
    remove(f + "_el");
    const std::string name = fs::path(f).filename().string();
    remove((fs::path(f).parent_path() / ("sem." + name + "_mutex")).string());
  }
  return removed;
}

}  // namespace argus::launch
