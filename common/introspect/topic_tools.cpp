#include "common/introspect/topic_tools.hpp"

#include <iomanip>
#include <map>
#include <memory>
#include <sstream>

#include "common/core/error.hpp"
#include "common/core/install_paths.hpp"
#include "common/core/log.hpp"
#include "common/core/time.hpp"
#include "common/core/utf8.hpp"
#include "common/dds/discovery.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/raw_type.hpp"
#include "common/dds/security.hpp"
#include "common/introspect/json_fields.hpp"
#include "common/introspect/observer.hpp"
#include "common/introspect/rate_meter.hpp"

namespace argus::introspect {
using namespace std::chrono_literals;


int list_topics(const ListOptions& o, app::ShutdownSignal& shutdown, std::ostream& out) {
  Observer obs(o.domain, "argus-topic-list");
  // Discovery of the tool's own (local) endpoints is not reported: what it lists is the
  // system looked at.
  if (shutdown.wait_for(ms(o.wait_s))) return 0;
  auto topics = obs.monitor.topics();
  if (o.json) {
    // Names come from other participants' discovery data: bytes, not necessarily UTF-8.
    const auto names = [](const std::set<std::string>& in) {
      std::vector<std::string> valid;
      for (const auto& n : in) valid.push_back(valid_utf8(n));
      return valid;
    };
    nlohmann::ordered_json arr = nlohmann::ordered_json::array();
    for (const auto& t : topics) {
      arr.push_back({{"topic", valid_utf8(t.name)},
                     {"type", valid_utf8(t.type_name)},
                     {"writers", t.writers},
                     {"readers", t.readers},
                     {"publishers", names(t.writer_participants)},
                     {"subscribers", names(t.reader_participants)}});
    }
    out << arr.dump(2) << "\n";
    return 0;
  }
  if (topics.empty()) {
    out << "no topics on domain " << o.domain << " (listened " << o.wait_s << " s)\n";
    return 0;
  }
  size_t wt = 5, wy = 4;
  for (const auto& t : topics) {
    wt = std::max(wt, t.name.size());
    wy = std::max(wy, t.type_name.size());
  }
  out << std::left << std::setw(static_cast<int>(wt + 2)) << "topic" << std::setw(static_cast<int>(wy + 2))
      << "type" << "writers (publishers) / readers (subscribers)\n";
  for (const auto& t : topics) {
    out << std::setw(static_cast<int>(wt + 2)) << t.name << std::setw(static_cast<int>(wy + 2))
        << t.type_name << t.writers << " (" << join(t.writer_participants) << ") / " << t.readers
        << " (" << join(t.reader_participants) << ")\n";
  }
  return 0;
}

struct TopicTap::Impl {
  Impl(uint32_t domain, const std::string& name) : obs(domain, name) {}
  Observer obs;
  std::string type_name;
  std::unique_ptr<dds::RawReader> reader;
  dds::RawSample sample;
};

TopicTap::TopicTap(uint32_t domain, const std::string& topic, double wait_s, const std::string& name,
                   size_t queue_capacity)
    : impl_(std::make_unique<Impl>(domain, name)) {
  impl_->type_name = wait_for_type(impl_->obs, topic, wait_s);
  impl_->reader = std::make_unique<dds::RawReader>(impl_->obs.participant, topic, impl_->type_name, qos::kMonitor,
                                                   dds::ReaderOptions{queue_capacity});
}

TopicTap::~TopicTap() = default;

const std::string& TopicTap::type_name() const { return impl_->type_name; }

bool TopicTap::take(std::vector<uint8_t>& bytes, std::chrono::milliseconds timeout, dds::SampleMeta* meta) {
  if (!impl_->reader->take(impl_->sample, meta, timeout)) return false;
  bytes.swap(impl_->sample.bytes);
  return true;
}

uint64_t TopicTap::lost() const { return impl_->reader->dropped() + impl_->reader->lost(); }

int echo_topic(const EchoOptions& o, app::ShutdownSignal& shutdown, std::ostream& out) {
  idl::TypeRegistry registry;
  registry.load_folder(paths::idl_dir());
  TopicTap tap(o.domain, o.topic, o.wait_s, "argus-topic-echo");
  const std::string& type_name = tap.type_name();
  const idl::TypePtr type = registry.find(type_name);
  if (!type) {
    throw runtime_error("type " + type_name + " of '" + o.topic + "' is not described by the IDL in " +
                        paths::idl_dir() + " (set ARGUS_IDL_DIR)");
  }
  if (!o.field.empty()) check_field_path(*type, o.field);
  std::vector<uint8_t> bytes;
  std::vector<std::string> columns;  // --csv: from the first sample
  uint64_t printed = 0, undecodable = 0;
  while (!shutdown.requested() && (o.count == 0 || printed < o.count)) {
    if (!tap.take(bytes, 100ms)) continue;
    try {
      json v = idl::cdr_to_json(*type, bytes, o.json);
      if (o.no_arrays) v = without_arrays(v);
      if (!o.field.empty()) v = select_field(v, o.field);
      if (o.csv) {
        const auto cells = flatten(v, o.field.empty() ? "value" : o.field);
        if (columns.empty()) {
          std::string header;
          for (const auto& [name, x] : cells) {
            columns.push_back(name);
            header += (header.empty() ? "" : ",") + csv_field(name);
          }
          out << header << "\n";
        }
        std::map<std::string, const json*> by_name;
        for (const auto& [name, x] : cells) by_name[name] = &x;
        std::string row;
        for (size_t i = 0; i < columns.size(); ++i) {
          const auto it = by_name.find(columns[i]);
          row += (i == 0 ? "" : ",") + (it == by_name.end() ? std::string() : csv_field(*it->second));
        }
        out << row << "\n" << std::flush;
      } else {
        out << v.dump() << "\n" << std::flush;
      }
      ++printed;
    } catch (const Error& e) {
      ++undecodable;
      ARGUS_WARN("a sample of " << bytes.size() << " bytes does not decode as " << type_name
                                << ": " << e.what());
    }
  }
  if (undecodable > 0) ARGUS_WARN(undecodable << " samples did not decode");
  return 0;
}

int hz_topic(const HzOptions& o, app::ShutdownSignal& shutdown, std::ostream& out) {
  TopicTap tap(o.domain, o.topic, o.wait_s, "argus-topic-hz", 1024);
  RateMeter meter(o.window);
  std::vector<uint8_t> bytes;
  dds::SampleMeta meta;
  auto next_print = std::chrono::steady_clock::now() + ms(o.print_period_s);
  out << "'" << o.topic << "' (" << tap.type_name() << ")\n";
  auto print = [&] {
    const RateStats s = meter.stats();
    std::ostringstream line;
    line.setf(std::ios::fixed);
    line.precision(3);
    line << "rate " << s.rate_hz << " Hz  interval min " << s.min_interval_s * 1e3 << " ms, max "
         << s.max_interval_s * 1e3 << " ms, std " << s.stddev_interval_s * 1e3 << " ms  ";
    line.precision(2);
    line << s.bytes_per_s / 1e6 << " MB/s  (window " << s.samples << ", total " << meter.total();
    if (tap.lost() > 0) line << ", lost " << tap.lost();
    line << ")";
    out << line.str() << "\n" << std::flush;
  };
  while (!shutdown.requested() && (o.count == 0 || meter.total() < o.count)) {
    if (tap.take(bytes, 20ms, &meta)) meter.add(meta.taken_monotonic_ns, bytes.size());
    if (std::chrono::steady_clock::now() >= next_print) {
      next_print += ms(o.print_period_s);
      print();
    }
  }
  print();
  return 0;
}

}  // namespace argus::introspect
