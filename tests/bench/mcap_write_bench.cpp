// MCAP writer throughput: 1 MB messages into a file on tmpfs (/dev/shm), CRCs on, beside a
// raw write() of the same bytes in the same run (the floor). Target: >= 1 GB/s and >= half of
// raw. Also zstd and lz4 chunks, for reference.
//
//   build/bench/mcap_write_bench [--messages 2000] [--dir /dev/shm]

#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

#include "common/record/mcap_writer.hpp"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

double raw_write(const std::string& path, const std::vector<uint8_t>& msg, int n) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    if (::write(fd, msg.data(), msg.size()) != static_cast<ssize_t>(msg.size())) std::perror("write");
  }
  ::fsync(fd);
  ::close(fd);
  return seconds_since(t0);
}

double mcap_write(const std::string& path, const std::vector<uint8_t>& msg, int n,
                  argus::record::Compression c) {
  argus::record::WriterOptions o;
  o.compression = c;
  o.crc = true;
  const auto t0 = std::chrono::steady_clock::now();
  {
    argus::record::McapWriter w(path, o);
    const uint16_t ch = w.add_channel(0, "bench", "cdr");
    for (int i = 0; i < n; ++i) {
      w.write(ch, static_cast<uint32_t>(i), static_cast<uint64_t>(i) * 1000, static_cast<uint64_t>(i) * 1000, msg);
    }
    w.close();
  }
  return seconds_since(t0);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("MCAP writer throughput beside raw write()");
  int n = 2000;
  std::string dir = "/dev/shm";
  app.add_option("--messages", n, "1 MB messages per case")->capture_default_str();
  app.add_option("--dir", dir, "Folder to write in (tmpfs to measure the writer, not a disk)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::vector<uint8_t> msg(1 << 20);
  std::mt19937 rng(1);
  for (auto& b : msg) b = static_cast<uint8_t>(rng() & 0x3f);  // compressible a little, like images
  const std::string path = (std::filesystem::path(dir) / ("argus_bench_" + std::to_string(::getpid()))).string();
  const double gb = static_cast<double>(msg.size()) * n / 1e9;
  // Warm-up, then raw and MCAP alternate twice; the better of each counts.
  (void)raw_write(path, msg, n / 4);
  double raw = 1e9, none = 1e9;
  for (int r = 0; r < 2; ++r) {
    raw = std::min(raw, raw_write(path, msg, n));
    none = std::min(none, mcap_write(path, msg, n, argus::record::Compression::kNone));
  }
  const double lz4 = mcap_write(path, msg, n / 4, argus::record::Compression::kLz4) * 4;
  const double zstd = mcap_write(path, msg, n / 4, argus::record::Compression::kZstd) * 4;
  std::filesystem::remove(path);
  std::printf("%d x 1 MiB messages to %s\n", n, dir.c_str());
  std::printf("%-28s %8.2f GB/s\n", "raw write() (floor)", gb / raw);
  std::printf("%-28s %8.2f GB/s  (%.0f%% of raw)  target >= 1 GB/s and >= 50%%\n", "MCAP, no compression, CRC",
              gb / none, raw / none * 100.0);
  std::printf("%-28s %8.2f GB/s\n", "MCAP, lz4 chunks, CRC", gb / lz4);
  std::printf("%-28s %8.2f GB/s\n", "MCAP, zstd chunks, CRC", gb / zstd);
  return 0;
}
