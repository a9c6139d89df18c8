// argus-image-probe: subscribes to an image topic and prints one line per image and a summary.
//
//   image seq=12 stamp_ns=1765600000123456789 768x576 bgr8 bytes=1327104 fnv1a=9f3c... latency_ms=0.41

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <thread>
#include <vector>

#include "argus/msg/sensorPubSubTypes.h"
#include "common/app/service_cli.hpp"
#include "common/app/shutdown.hpp"
#include "common/convert/image.hpp"
#include "common/core/checksum.hpp"
#include "common/core/log.hpp"
#include "common/core/statistics.hpp"
#include "common/core/time.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "image_probe.pb.h"

namespace {

int run(const argus::config::ImageProbeConfig& cfg, uint32_t domain,
        argus::app::ShutdownSignal& shutdown) {
  using namespace std::chrono_literals;
  argus::dds::Participant participant(argus::app::participant_options(cfg.dds(), domain, cfg.name()));
  argus::dds::StatusPublisher status(participant, cfg.name(), cfg.dds().status_period_s());
  argus::dds::ReaderOptions ro;
  ro.queue_capacity = cfg.queue_capacity();
  argus::dds::Reader<argus::msg::ImagePubSubType> reader(participant, cfg.topic(),
                                                         cfg.qos_profile(), ro);
  status.set_state(argus::msg::SERVICE_READY, "listening on " + cfg.topic());
  ARGUS_INFO("listening on '" << cfg.topic() << "', domain " << domain);

  argus::msg::Image image;
  argus::dds::SampleMeta meta;
  std::vector<double> latencies_ms;
  uint64_t received = 0, invalid = 0;
  const int64_t start = argus::time::monotonic_ns();
  int64_t first = 0, last = 0;
  const int64_t timeout_ns = argus::time::s_to_ns(cfg.timeout_s());
  bool timed_out = false;
  while (!shutdown.requested() && (cfg.count() == 0 || received < cfg.count())) {
    if (timeout_ns > 0 && argus::time::monotonic_ns() - start > timeout_ns) {
      timed_out = true;
      break;
    }
    if (!reader.take(image, &meta, 100ms)) continue;
    if (cfg.process_delay_ms() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(cfg.process_delay_ms()));
    const int64_t now_wall = argus::time::wall_clock_ns();
    ++received;
    status.add_in();
    last = argus::time::monotonic_ns();
    if (first == 0) first = last;
    std::string error;
    const cv::Mat view = argus::convert::view(image, &error);
    if (view.empty()) {
      ++invalid;
      status.add_input_error();
      ARGUS_WARN("image seq=" << image.header().seq() << " is invalid: " << error);
      continue;
    }
    // Latency only for wall-clock stamps (REALTIME); a LOCKSTEP stamp is simulation time
    // (DESIGN.md section 5), which starts at 0: a stamp more than a day away from now is one.
    const int64_t age_ns = now_wall - image.header().stamp_ns();
    const bool wall_stamp = age_ns > -86'400'000'000'000LL && age_ns < 86'400'000'000'000LL;
    const double latency_ms = argus::time::ns_to_ms(age_ns);
    if (wall_stamp) latencies_ms.push_back(latency_ms);
    if (cfg.print_every() > 0 && (received - 1) % cfg.print_every() == 0) {
      char latency[48];
      if (wall_stamp) {
        std::snprintf(latency, sizeof latency, " latency_ms=%.3f", latency_ms);
      } else {
        std::snprintf(latency, sizeof latency, " t_sim_s=%.3f", argus::time::ns_to_s(image.header().stamp_ns()));
      }
      std::printf("image seq=%" PRIu64 " stamp_ns=%" PRId64 " %ux%u %s bytes=%zu fnv1a=%016" PRIx64 "%s\n",
                  static_cast<uint64_t>(image.header().seq()),
                  static_cast<int64_t>(image.header().stamp_ns()), image.width_px(),
                  image.height_px(), image.encoding().c_str(), image.data().size(),
                  argus::fnv1a64(image.data()), latency);
      std::fflush(stdout);
    }
  }
  const double span_s = argus::time::ns_to_s(last - first);
  std::printf("argus-image-probe: received %" PRIu64 " images on '%s'", received,
              cfg.topic().c_str());
  if (received > 1 && span_s > 0) {
    std::printf(" (%.1f Hz)", static_cast<double>(received - 1) / span_s);
  }
  std::printf(", %" PRIu64 " dropped, %" PRIu64 " lost, %" PRIu64 " invalid", reader.dropped(),
              reader.lost(), invalid);
  if (!latencies_ms.empty()) {
    std::printf("; latency p50 %.3f ms, p99 %.3f ms", argus::percentile(latencies_ms, 0.5),
                argus::percentile(latencies_ms, 0.99));
  }
  std::printf("%s\n", timed_out ? "; TIMED OUT before the expected count" : "");
  std::fflush(stdout);
  return timed_out ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string binary = "argus-image-probe";
  argus::log::set_service_name(binary);
  argus::app::ServiceCli cli(binary, "Prints what arrives on an image topic: one line per "
                                     "image (seq, stamp, size, checksum, latency) and a summary.");
  cli.add_config_option("--topic", "topic", "Image topic");
  cli.add_config_option("--count", "count", "Exit after N images (0 = until a stop signal)");
  cli.add_config_option("--timeout", "timeout_s", "Exit 1 if COUNT images have not arrived after S seconds");
  cli.add_config_option("--print-every", "print_every", "Print every n-th image (0 = summary only)");
  if (const auto code = cli.parse(argc, argv)) return *code;
  return argus::app::run_main(binary, [&] {
    argus::config::ImageProbeConfig cfg;
    argus::config::LoadedConfig loaded;
    if (cli.load(&cfg, &loaded)) return 0;
    argus::log::set_service_name(cfg.name());
    const uint32_t domain = argus::dds::resolve_domain(cli.domain_flag(), cfg.dds().domain_id());
    argus::app::ShutdownSignal shutdown;
    return run(cfg, domain, shutdown);
  });
}
