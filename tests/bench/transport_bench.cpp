// Transport benchmark: 768x576 BGR frames (1.33 MB, the size of a 1.38 MB frame class) from
// one process to another over DDS, at 30 Hz and flat out, with
//   - the argus default profile (deploy/profiles/argus_default.xml, "image_stream" QoS),
//   - Fast DDS with its built-in default profile (same code, no XML),
//   - and a plain memcpy of the same buffer (the physical floor),
// all measured in the same run. One-way latency = the subscriber's service thread taking the
// sample (after the listener -> queue hand-off of common/dds) minus the publisher's
// CLOCK_MONOTONIC stamp taken just before write(); the clock is system-wide on one host.
//
//   build/bench/transport_bench [--frames-30hz 600] [--frames-flat 600] [--rounds 3]

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>

#include "argus/msg/sensorPubSubTypes.h"
#include "common/core/time.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/writer.hpp"
#include "tests/support/domain.hpp"
#include "tests/support/process.hpp"

namespace {

using namespace std::chrono_literals;
using argus::time::monotonic_ns;

constexpr uint32_t kWidth = 768, kHeight = 576;
constexpr size_t kFrameBytes = size_t{kWidth} * kHeight * 3;

struct Stats {
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
};

Stats stats_of(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))]; };
  s.p50_ms = at(0.5);
  s.p99_ms = at(0.99);
  s.max_ms = v.back();
  return s;
}

// "argus" = image_stream QoS (live: keep-last, data-sharing); "lossless" = the argus
// profile's lossless QoS (reliable keep-all, the recorder's and lockstep's path).
const char* qos_of(const std::string& profile) {
  return profile == "lossless" ? argus::qos::kLossless : argus::qos::kImageStream;
}

std::string profile_path(const std::string& profile) {
  if (profile == "fastdds") return argus::dds::kFastDdsDefaultProfile;  // no XML at all
  return std::string(ARGUS_SOURCE_DIR) + "/deploy/profiles/argus_default.xml";
}

// --- subscriber process ------------------------------------------------------------------
int run_subscriber(uint32_t domain, const std::string& profile, const std::string& topic,
                   int count, int warmup) {
  argus::dds::ParticipantOptions po;
  po.domain_id = domain;
  po.profiles_file = profile_path(profile);
  po.name = "bench_sub";
  argus::dds::Participant participant(po);
  argus::dds::ReaderOptions ro;
  ro.queue_capacity = 1024;
  argus::dds::Reader<argus::msg::ImagePubSubType> reader(participant, topic, qos_of(profile),
                                                         ro);
  argus::msg::Image image;
  argus::dds::SampleMeta meta;
  std::vector<double> service_ms, listener_ms;
  int received = 0;
  int64_t first_ns = 0, last_ns = 0;
  const int total = warmup + count;
  auto idle_since = std::chrono::steady_clock::now();
  while (received < total) {
    if (!reader.take(image, &meta, 50ms)) {
      // The publisher is done when nothing came for 3 s (after it started sending).
      if (std::chrono::steady_clock::now() - idle_since > 3s && received > 0) break;
      if (std::chrono::steady_clock::now() - idle_since > 30s) break;
      continue;
    }
    const int64_t now = monotonic_ns();
    idle_since = std::chrono::steady_clock::now();
    const auto seq = static_cast<int>(image.header().seq());
    ++received;
    if (seq < warmup) continue;
    if (first_ns == 0) first_ns = now;
    last_ns = now;
    service_ms.push_back(argus::time::ns_to_ms(now - image.header().stamp_ns()));
    listener_ms.push_back(argus::time::ns_to_ms(meta.taken_monotonic_ns - image.header().stamp_ns()));
    if (image.data().size() != kFrameBytes) std::fprintf(stderr, "bad frame size\n");
  }
  // Raw samples: the publisher pools them over rounds and computes the statistics.
  for (size_t i = 0; i < service_ms.size(); ++i) {
    std::printf("LAT %.5f %.5f\n", service_ms[i], listener_ms[i]);
  }
  std::printf("SPAN %.6f\n", argus::time::ns_to_s(last_ns - first_ns));
  return 0;
}

// --- publisher (this process) ------------------------------------------------------------
struct Result {
  std::string name;
  int sent = 0;
  int received = 0;
  double p50 = 0, p99 = 0, max = 0, lp50 = 0, lp99 = 0, fps = 0;
};

// Raw measurements of one case, pooled over rounds.
struct Samples {
  int sent = 0;
  std::vector<double> service_ms, listener_ms;
  double span_s = 0;  // sum over rounds of first-to-last receive time
  int spans = 0;      // frames covered by span_s (received - 1 per round)
};

void run_round(const std::string& self, const std::string& profile, double rate_hz, int count,
               Samples* acc) {
  constexpr int kWarmup = 20;
  argus::test::DomainLease domain;
  const std::string topic = argus::test::unique_name("bench") + "/image";
  argus::test::Process sub(self, {"--role", "sub", "--domain", domain.str(), "--profile", profile,
                                  "--topic", topic, "--count", std::to_string(count), "--warmup",
                                  std::to_string(kWarmup)});
  argus::dds::ParticipantOptions po;
  po.domain_id = domain.id();
  po.profiles_file = profile_path(profile);
  po.name = "bench_pub";
  {
    argus::dds::Participant participant(po);
    argus::dds::Writer<argus::msg::ImagePubSubType> writer(participant, topic, qos_of(profile));
    if (!writer.wait_for_matched(1, 20s)) {
      std::fprintf(stderr, "%s: subscriber never matched\n", profile.c_str());
      return;
    }
    std::this_thread::sleep_for(300ms);  // let discovery settle on both sides
    argus::msg::Image image;
    image.width_px(kWidth);
    image.height_px(kHeight);
    image.encoding("bgr8");
    image.step_bytes(kWidth * 3);
    image.data().resize(kFrameBytes);
    for (size_t i = 0; i < kFrameBytes; ++i) image.data()[i] = static_cast<uint8_t>(i * 7);
    const int64_t period = argus::time::period_ns(rate_hz);
    auto next = std::chrono::steady_clock::now();
    for (int i = 0; i < kWarmup + count; ++i) {
      if (period > 0) {
        std::this_thread::sleep_until(next);
        next += std::chrono::nanoseconds(period);
      }
      image.header().seq(static_cast<uint64_t>(i));
      image.data()[0] = static_cast<uint8_t>(i);
      image.header().stamp_ns(monotonic_ns());
      writer.write(image);
    }
    acc->sent += count;
    writer.wait_for_acknowledgments(std::chrono::milliseconds(5000));
    (void)sub.wait(60s);
  }
  std::istringstream out(sub.out());
  std::string tag;
  int got = 0;
  while (out >> tag) {
    if (tag == "LAT") {
      double a = 0, b = 0;
      out >> a >> b;
      acc->service_ms.push_back(a);
      acc->listener_ms.push_back(b);
      ++got;
    } else if (tag == "SPAN") {
      double span = 0;
      out >> span;
      acc->span_s += span;
      acc->spans += std::max(got - 1, 0);
    }
  }
  if (got == 0) std::fprintf(stderr, "%s: no samples\n%s\n", profile.c_str(), sub.err().c_str());
}

Result summarize(const std::string& name, const Samples& s) {
  Result r;
  r.name = name;
  r.sent = s.sent;
  r.received = static_cast<int>(s.service_ms.size());
  const Stats a = stats_of(s.service_ms);
  const Stats b = stats_of(s.listener_ms);
  r.p50 = a.p50_ms;
  r.p99 = a.p99_ms;
  r.max = a.max_ms;
  r.lp50 = b.p50_ms;
  r.lp99 = b.p99_ms;
  r.fps = s.span_s > 0 ? s.spans / s.span_s : 0.0;
  return r;
}

Result run_memcpy(int count) {
  // Cold copies: rotate through buffers that together exceed the last-level cache.
  constexpr int kBuffers = 24;
  std::vector<std::vector<uint8_t>> src(kBuffers, std::vector<uint8_t>(kFrameBytes, 1));
  std::vector<std::vector<uint8_t>> dst(kBuffers, std::vector<uint8_t>(kFrameBytes, 2));
  std::vector<double> ms;
  const int64_t t0 = monotonic_ns();
  for (int i = 0; i < count; ++i) {
    const auto k = static_cast<size_t>(i % kBuffers);
    const int64_t a = monotonic_ns();
    std::memcpy(dst[k].data(), src[k].data(), kFrameBytes);
    ms.push_back(argus::time::ns_to_ms(monotonic_ns() - a));
  }
  const double span = argus::time::ns_to_s(monotonic_ns() - t0);
  const Stats s = stats_of(ms);
  Result r;
  r.name = "memcpy (floor)";
  r.sent = r.received = count;
  r.p50 = s.p50_ms;
  r.p99 = s.p99_ms;
  r.max = s.max_ms;
  r.fps = count / span;
  return r;
}

void print(const Result& r) {
  const double mbps = r.fps * static_cast<double>(kFrameBytes) / 1e6;
  std::printf("%-28s %6d/%-6d %9.3f %9.3f %9.3f %10.3f %10.3f %9.1f %9.0f\n", r.name.c_str(),
              r.received, r.sent, r.p50, r.p99, r.max, r.lp50, r.lp99, r.fps, mbps);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("DDS image transport benchmark (argus profile vs Fast DDS default vs memcpy)");
  std::string role = "pub", profile = "argus", topic;
  uint32_t domain = 0;
  int count = 0, warmup = 20, frames_30hz = 600, frames_flat = 600, rounds = 3;
  app.add_option("--role", role, "pub (default, runs everything) or sub (child process)");
  app.add_option("--profile", profile, "sub: argus or fastdds");
  app.add_option("--domain", domain, "sub: DDS domain");
  app.add_option("--topic", topic, "sub: topic");
  app.add_option("--count", count, "sub: frames to measure");
  app.add_option("--warmup", warmup, "sub: frames to ignore first");
  app.add_option("--frames-30hz", frames_30hz, "frames per 30 Hz case");
  app.add_option("--frames-flat", frames_flat, "frames per flat-out case");
  app.add_option("--rounds", rounds, "rounds the cases take turns in")->check(CLI::Range(1, 100));
  CLI11_PARSE(app, argc, argv);
  if (role == "sub") return run_subscriber(domain, profile, topic, count, warmup);

  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  std::printf("frames: %ux%u bgr8 = %zu bytes; one-way latency in ms; 'service' = taken by the "
              "service thread, 'listener' = taken by the DDS listener\n",
              kWidth, kHeight, kFrameBytes);
  std::printf("%-28s %13s %9s %9s %9s %10s %10s %9s %9s\n", "case", "recv/sent", "p50", "p99",
              "max", "lsn p50", "lsn p99", "frames/s", "MB/s");
  // The cases take turns, round by round, so that drifts of this shared machine (other load,
  // frequency, caches) fall on both profiles alike.
  const char* profiles[] = {"argus", "fastdds"};
  std::map<std::string, Samples> at30, flat;
  for (int round = 0; round < rounds; ++round) {
    for (const char* prof : profiles) {
      run_round(self, prof, 30.0, frames_30hz / rounds, &at30[prof]);
      run_round(self, prof, 0.0, frames_flat / rounds, &flat[prof]);
    }
    run_round(self, "lossless", 0.0, frames_flat / rounds, &flat["lossless"]);
    std::fprintf(stderr, "round %d/%d done\n", round + 1, rounds);
  }
  std::vector<Result> results;
  for (const char* prof : profiles) {
    const std::string label = std::string(prof) == "argus" ? "argus profile" : "Fast DDS default";
    results.push_back(summarize(label + ", 30 Hz", at30[prof]));
    print(results.back());
    results.push_back(summarize(label + ", flat out", flat[prof]));
    print(results.back());
  }
  results.push_back(summarize("argus lossless, flat out", flat["lossless"]));
  print(results.back());
  results.push_back(run_memcpy(frames_flat));
  print(results.back());
  const Result& argus30 = results[0];
  const Result& fast30 = results[2];
  const Result& floor = results.back();
  std::printf("\nargus 30 Hz: p50 %.3f ms (target <= 0.3), p99 %.3f ms (target <= 1.5), lost %d\n",
              argus30.p50, argus30.p99, argus30.sent - argus30.received);
  if (fast30.p50 > 0) {
    std::printf("ratios at 30 Hz: Fast DDS default / argus p50 = %.1fx, p99 = %.1fx; argus p50 / "
                "memcpy p50 = %.1fx\n",
                fast30.p50 / argus30.p50, fast30.p99 / argus30.p99, argus30.p50 / floor.p50);
  }
  return 0;
}
