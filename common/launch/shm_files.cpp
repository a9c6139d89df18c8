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

std::set<std::string> shm_files_in_use() {
  std::set<std::string> all;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const auto files = mapped_shm_files(static_cast<pid_t>(std::stol(name)));
    all.insert(files.begin(), files.end());
  }
  return all;
}

std::set<std::string> remove_unused_shm_files(const std::set<std::string>& candidates) {
  std::set<std::string> removed;
  if (candidates.empty()) return removed;
  const auto in_use = shm_files_in_use();
  for (const auto& f : candidates) {
    std::error_code ec;
    if (in_use.count(f) != 0 || !fs::exists(f, ec)) continue;
    if (fs::remove(f, ec)) removed.insert(f);
  }
  return removed;
}

}  // namespace argus::launch
