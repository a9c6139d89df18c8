#pragma once
// What the DDS Security tests share (security_test, multi_host_test): keystores made by the
// project's own script, and images whose pixels spell a marker that a LeakWatch looks for.

#include <map>
#include <string>
#include <vector>

namespace argus::test {

/// The byte string written into the marker images' pixels.
inline const std::string kLeakMarker = "ARGUS-SECRET-MARKER-7f3a9c";

/// Runs deploy/security/make_keystore.sh with `args` (KEYSTORE [options] [IDENTITY ...]);
/// a Google Test failure when it does not exit 0.
void make_keystore(const std::vector<std::string>& args);

/// A fresh folder (removed at exit) with one PNG of `width` x `height` and `channels` (1 or 3)
/// whose bytes repeat kLeakMarker. A grey image converted to grey or BGR keeps its bytes.
[[nodiscard]] std::string marker_image_folder(int width, int height, int channels);

/// The environment of a secure process: the keystore and its identity in it.
[[nodiscard]] std::map<std::string, std::string> secure_env(const std::string& keystore, const std::string& identity);

}  // namespace argus::test
