#pragma once
// Where the installed data of argus lives, found from the running binary: binaries in
// <prefix>/bin, data in <prefix>/share/argus (the build tree has the same layout).

#include <string>

namespace argus::paths {

/// Folder of the running executable.
[[nodiscard]] std::string binary_dir();
/// <binary_dir>/../share/argus
[[nodiscard]] std::string share_dir();
/// The IDL files (share_dir()/idl), unless ARGUS_IDL_DIR names another folder.
[[nodiscard]] std::string idl_dir();

}  // namespace argus::paths
