// Replays the fuzz corpus (tests/fuzz/corpus/<harness>/) and the inputs that once crashed
// (tests/fuzz/regressions/<harness>/) through the harness bodies, in the normal build: what
// the fuzzers found stays fixed. A broken invariant aborts the test binary.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/harness.hpp"

namespace argus::fuzz {
namespace {

namespace fs = std::filesystem;
using Harness = int (*)(const uint8_t*, size_t);

// Runs every file of corpus/<name>/ and regressions/<name>/; returns how many.
size_t replay(const std::string& name, Harness harness) {
  size_t n = 0;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(ARGUS_FUZZ_DIR) / kind / name;
    if (!fs::is_directory(dir)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      SCOPED_TRACE(f.string());
      std::ifstream in(f, std::ios::binary);
      const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      EXPECT_EQ(harness(bytes.data(), bytes.size()), 0);
      ++n;
    }
  }
  return n;
}

TEST(FuzzRegression, McapReader) { EXPECT_GT(replay("mcap_reader_fuzz", mcap_reader), 0u); }
TEST(FuzzRegression, CdrDecode) { EXPECT_GT(replay("cdr_decode_fuzz", cdr_decode), 0u); }
TEST(FuzzRegression, ConfigLoader) { EXPECT_GT(replay("config_loader_fuzz", config_loader), 0u); }

}  // namespace
}  // namespace argus::fuzz
