// argus topic delay | bw: latency and bandwidth of a topic, over a window of samples.
#include <cmath>
#include <deque>
#include <sstream>

#include "common/core/format.hpp"
#include "common/core/install_paths.hpp"
#include "common/dds/reader.hpp"
#include "common/idl/leading_stamp.hpp"
#include "common/introspect/observer.hpp"
#include "common/introspect/topic_tools.hpp"

namespace argus::introspect {
using namespace std::chrono_literals;

namespace {

// mean/min/max/std of the last `capacity` values.
class Window {
 public:
  explicit Window(size_t capacity) : capacity_(std::max<size_t>(capacity, 1)) {}
  void add(double v) {
    values_.push_back(v);
    if (values_.size() > capacity_) values_.pop_front();
  }
  [[nodiscard]] bool empty() const { return values_.empty(); }
  [[nodiscard]] size_t size() const { return values_.size(); }
  [[nodiscard]] double mean() const {
    double s = 0;
    for (const double v : values_) s += v;
    return values_.empty() ? 0 : s / static_cast<double>(values_.size());
  }
  [[nodiscard]] double min() const { return values_.empty() ? 0 : *std::min_element(values_.begin(), values_.end()); }
  [[nodiscard]] double max() const { return values_.empty() ? 0 : *std::max_element(values_.begin(), values_.end()); }
  [[nodiscard]] double stddev() const {
    if (values_.size() < 2) return 0;
    const double m = mean();
    double s = 0;
    for (const double v : values_) s += (v - m) * (v - m);
    return std::sqrt(s / static_cast<double>(values_.size() - 1));
  }
  [[nodiscard]] nlohmann::ordered_json json(double scale) const {
    return {{"mean", mean() * scale}, {"min", min() * scale}, {"max", max() * scale}, {"std", stddev() * scale},
            {"samples", size()}};
  }

 private:
  size_t capacity_;
  std::deque<double> values_;
};

std::string line_of(const Window& w, double scale, const char* unit, int digits) {
  std::ostringstream s;
  s << "mean " << format::fixed(w.mean() * scale, digits) << " " << unit << "  min " << format::fixed(w.min() * scale, digits)
    << "  max " << format::fixed(w.max() * scale, digits) << "  std " << format::fixed(w.stddev() * scale, digits);
  return s.str();
}

// Runs `on_sample` for each sample until count/signal, `on_print` every print period and once at the end.
template <typename OnSample, typename OnPrint>
void stats_loop(const StatsOptions& o, app::ShutdownSignal& shutdown, TopicTap& tap, OnSample on_sample,
                OnPrint on_print) {
  std::vector<uint8_t> bytes;
  dds::SampleMeta meta;
  uint64_t n = 0;
  auto next_print = std::chrono::steady_clock::now() + ms(o.print_period_s);
  while (!shutdown.requested() && (o.count == 0 || n < o.count)) {
    if (tap.take(bytes, 20ms, &meta)) {
      on_sample(bytes, meta);
      ++n;
    }
    if (std::chrono::steady_clock::now() >= next_print) {
      next_print += ms(o.print_period_s);
      on_print(n);
    }
  }
  on_print(n);
}

}  // namespace

int delay_topic(const StatsOptions& o, app::ShutdownSignal& shutdown, std::ostream& out) {
  TopicTap tap(o.domain, o.topic, o.wait_s, "argus-topic-delay", 1024);
  idl::TypeRegistry registry;
  registry.load_folder(paths::idl_dir());
  const idl::TypePtr type = registry.find(tap.type_name());
  const bool stamped = type && idl::has_leading_stamp(*type);
  Window stamp_delay(o.window), transport(o.window);
  bool simulation_time = false;
  if (!o.json) {
    out << "'" << o.topic << "' (" << tap.type_name() << ")"
        << (stamped ? "" : ": no header stamp, the DDS write-to-receive delay only") << "\n";
  }
  stats_loop(
      o, shutdown, tap,
      [&](const std::vector<uint8_t>& bytes, const dds::SampleMeta& meta) {
        if (meta.source_timestamp_ns > 0) {
          transport.add(static_cast<double>(meta.reception_timestamp_ns - meta.source_timestamp_ns) * 1e-9);
        }
        if (!stamped) return;
        const auto stamp = idl::leading_stamp_ns(*type, bytes);
        if (!stamp) return;
        const double d = static_cast<double>(meta.reception_timestamp_ns - *stamp) * 1e-9;
        // A stamp a day away from the wall clock is simulation time (LOCKSTEP), not a delay.
        if (std::abs(d) > 86400) {
          simulation_time = true;
        } else {
          stamp_delay.add(d);
        }
      },
      [&](uint64_t n) {
        if (o.json) {
          nlohmann::ordered_json j{{"topic", o.topic}, {"messages", n}};
          if (!stamp_delay.empty()) j["stamp_to_receive_ms"] = stamp_delay.json(1e3);
          if (!transport.empty()) j["write_to_receive_ms"] = transport.json(1e3);
          j["simulation_time_stamps"] = simulation_time;
          out << j.dump() << "\n" << std::flush;
          return;
        }
        std::ostringstream s;
        if (!stamp_delay.empty()) s << "stamp -> receive: " << line_of(stamp_delay, 1e3, "ms", 3) << "  ";
        if (simulation_time && stamp_delay.empty()) s << "stamps are simulation time (LOCKSTEP): no stamp delay  ";
        if (!transport.empty()) s << "write -> receive: " << line_of(transport, 1e3, "ms", 3) << "  ";
        s << "(window " << std::max(stamp_delay.size(), transport.size()) << ", total " << n << ")";
        out << s.str() << "\n" << std::flush;
      });
  return 0;
}

int bw_topic(const StatsOptions& o, app::ShutdownSignal& shutdown, std::ostream& out) {
  TopicTap tap(o.domain, o.topic, o.wait_s, "argus-topic-bw", 1024);
  Window sizes(o.window);
  std::deque<std::pair<int64_t, double>> arrivals;  // (monotonic ns, bytes) of the window
  if (!o.json) out << "'" << o.topic << "' (" << tap.type_name() << ")\n";
  stats_loop(
      o, shutdown, tap,
      [&](const std::vector<uint8_t>& bytes, const dds::SampleMeta& meta) {
        sizes.add(static_cast<double>(bytes.size()));
        arrivals.emplace_back(meta.taken_monotonic_ns, static_cast<double>(bytes.size()));
        if (arrivals.size() > std::max<size_t>(o.window, 2)) arrivals.pop_front();
      },
      [&](uint64_t n) {
        double rate = 0;
        if (arrivals.size() >= 2) {
          double b = 0;
          for (size_t i = 1; i < arrivals.size(); ++i) b += arrivals[i].second;
          const double span = static_cast<double>(arrivals.back().first - arrivals.front().first) * 1e-9;
          rate = span > 0 ? b / span : 0;
        }
        if (o.json) {
          nlohmann::ordered_json j{{"topic", o.topic}, {"messages", n}, {"bytes_per_s", rate}};
          if (!sizes.empty()) j["size_bytes"] = sizes.json(1.0);
          out << j.dump() << "\n" << std::flush;
          return;
        }
        out << format::fixed(rate / 1e6, 3) << " MB/s  size " << line_of(sizes, 1e-3, "kB", 3) << "  (window "
            << sizes.size() << ", total " << n << ")\n"
            << std::flush;
      });
  return 0;
}

}  // namespace argus::introspect
