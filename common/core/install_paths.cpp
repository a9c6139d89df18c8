#include "common/core/install_paths.hpp"

#include <cstdlib>
#include <filesystem>

namespace argus::paths {
namespace fs = std::filesystem;

std::string binary_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string share_dir() {
  return (fs::path(binary_dir()) / ".." / "share" / "argus").lexically_normal().string();
}

std::string idl_dir() {
  if (const char* env = std::getenv("ARGUS_IDL_DIR"); env != nullptr && *env != '\0') return env;
  return (fs::path(share_dir()) / "idl").string();
}

}  // namespace argus::paths
