#include "services/recorder/node.hpp"

#include <filesystem>
#include <iomanip>
#include <sstream>

#include "common/app/service_cli.hpp"
#include "common/core/error.hpp"
#include "common/core/format.hpp"
#include "common/core/install_paths.hpp"
#include "common/core/log.hpp"
#include "common/core/time.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/topics.hpp"
#include "common/idl/leading_stamp.hpp"

namespace argus::recorder {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

std::string part_path(const std::string& output, int index, bool splitting) {
  if (!splitting) return output;
  const fs::path p(output);
  std::ostringstream name;
  name << p.stem().string() << "_" << std::setw(3) << std::setfill('0') << index << p.extension().string();
  return (p.parent_path() / name.str()).string();
}

std::string snapshot_path(const std::string& output, int index) {
  const fs::path p(output);
  std::ostringstream name;
  name << p.stem().string() << "_snapshot_" << std::setw(3) << std::setfill('0') << index << p.extension().string();
  return (p.parent_path() / name.str()).string();
}

std::string format_summary(const RecordSummary& s) {
  uint64_t stored = 0, lost = 0;
  for (const auto& t : s.topics) {
    stored += t.stored;
    lost += t.lost;
  }
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << "argus-record: " << stored << " messages from " << s.topics.size() << " topics in "
      << s.elapsed_s << " s, " << static_cast<double>(s.bytes_written) / 1e6 << " MB in "
      << s.files.size() << (s.files.size() == 1 ? " file" : " files") << ", " << lost << " lost\n";
  size_t w = 5;
  for (const auto& t : s.topics) w = std::max(w, t.topic.size());
  out << "  " << std::left << std::setw(static_cast<int>(w + 2)) << "topic" << std::setw(28) << "type"
      << std::right << std::setw(10) << "stored" << std::setw(8) << "lost" << "\n";
  for (const auto& t : s.topics) {
    out << "  " << std::left << std::setw(static_cast<int>(w + 2)) << t.topic << std::setw(28) << t.type
        << std::right << std::setw(10) << t.stored << std::setw(8) << t.lost << "\n";
  }
  for (const auto& f : s.files) out << "  file: " << f << "\n";
  if (s.clock_steps > 0) {
    out << "  the wall clock stepped " << s.clock_steps << (s.clock_steps == 1 ? " time" : " times")
        << " while recording: log times follow the monotonic clock, stamps jump with it (argus bag info)\n";
  }
  if (!s.error.empty()) out << "  ERROR: " << s.error << "\n";
  return out.str();
}

namespace {
dds::ParticipantOptions options(const config::RecorderConfig& cfg, uint32_t domain,
                                const std::string& suffix, dds::DiscoveryMonitor* listener) {
  dds::ParticipantOptions o = app::participant_options(cfg.dds(), domain, cfg.name() + suffix);
  o.listener = listener;
  return o;
}
}  // namespace

RecorderNode::RecorderNode(const config::RecorderConfig& cfg, uint32_t domain,
                           app::ShutdownSignal& shutdown, app::SignalEvent* snapshot_signal)
    : cfg_(cfg),
      shutdown_(shutdown),
      filter_({cfg.topics().begin(), cfg.topics().end()}, cfg.include_regex(), cfg.exclude_regex()),
      status_participant_(options(cfg, domain, "", nullptr)),
      status_(status_participant_, cfg.name(), cfg.dds().status_period_s()),
      raw_participant_(options(cfg, domain, "_raw", &monitor_)),
      snapshot_signal_(snapshot_signal) {
  registry_.load_folder(paths::idl_dir());
  (void)record::parse_compression(cfg_.compression());  // checked before any file exists
  if (snapshot_mode()) {
    buffer_ = std::make_unique<SnapshotBuffer>(static_cast<uint64_t>(time::s_to_ns(cfg_.snapshot_s())),
                                               static_cast<uint64_t>(cfg_.snapshot_max_mib()) << 20);
    trigger_ = std::make_unique<dds::Reader<msg::RecordTriggerPubSubType>>(
        status_participant_, topics::kRecordTrigger, qos::kStateStream, dds::ReaderOptions{16});
    status_.set_state(msg::SERVICE_READY, "keeping the last " + format::fixed(cfg_.snapshot_s(), 1) +
                                              " s for a snapshot (" + snapshot_path(cfg_.output(), 0) + " ...)");
    return;
  }
  open_file(part_path(cfg_.output(), 0, cfg_.split_size_mib() > 0 || cfg_.split_duration_s() > 0));
  status_.set_state(msg::SERVICE_READY, "recording to " + cfg_.output());
}

RecorderNode::~RecorderNode() {
  // Readers go before the participant that owns them.
  subs_.clear();
}

void RecorderNode::open_file(const std::string& path) {
  record::WriterOptions wo;
  wo.library = "argus-record";
  wo.compression = record::parse_compression(cfg_.compression());
  wo.chunk_size = static_cast<size_t>(cfg_.chunk_size_kib()) * 1024;
  writer_ = std::make_unique<record::McapWriter>(path, wo);
  schema_ids_.clear();
  file_steps_.clear();
  for (auto& [topic, sub] : subs_) sub.channel = -1;
  summary_.files.push_back(path);
  file_started_ = Clock::now();
  ARGUS_INFO("recording to " << path);
}

void RecorderNode::close_file(const std::map<std::string, uint64_t>* stored) {
  if (!writer_) return;
  std::map<std::string, std::string> counts;
  for (const auto& [topic, sub] : subs_) {
    uint64_t n = sub.summary.stored;
    if (stored != nullptr) n = stored->count(topic) != 0 ? stored->at(topic) : 0;
    counts["stored." + topic] = std::to_string(n);
    counts["lost." + topic] = std::to_string(sub.reader->dropped() + sub.reader->lost());
  }
  counts["clock_steps"] = std::to_string(file_steps_.size());
  for (size_t i = 0; i < file_steps_.size(); ++i) {
    counts["clock_step." + std::to_string(i + 1)] =
        std::to_string(file_steps_[i].first) + " " + std::to_string(file_steps_[i].second);
  }
  writer_->add_metadata("argus.recorder", counts);
  writer_->close();
  summary_.bytes_written += writer_->stats().bytes_written;
  writer_.reset();
}

int RecorderNode::channel_for(const std::string& topic, Subscription& sub) {
  if (sub.channel >= 0) return sub.channel;
  uint16_t schema = 0;
  if (sub.idl) {
    auto it = schema_ids_.find(sub.type);
    if (it == schema_ids_.end()) {
      const std::string text = registry_.schema_text(sub.type);
      it = schema_ids_
               .emplace(sub.type, writer_->add_schema(sub.type, "omgidl",
                                                      {reinterpret_cast<const uint8_t*>(text.data()), text.size()}))
               .first;
    }
    schema = it->second;
  }
  sub.channel = writer_->add_channel(schema, topic, "cdr", {{"dds_type", sub.type}});
  return sub.channel;
}

void RecorderNode::discover() {
  for (const auto& t : monitor_.topics()) {
    if (t.writers == 0 || subs_.count(t.name) != 0 || !filter_.selected(t.name)) continue;
    Subscription sub;
    sub.type = t.type_name;
    sub.idl = registry_.find(t.type_name);
    if (!sub.idl) {
      ARGUS_WARN("type " << t.type_name << " of '" << t.name
                         << "' is not in the installed IDL: recorded without a schema");
    }
    dds::ReaderOptions ro;
    ro.queue_capacity = cfg_.queue_capacity();
    const char* profile = t.writers_keep_history ? qos::kLosslessHistory : qos::kLossless;
    sub.reader = std::make_unique<dds::RawReader>(raw_participant_, t.name, t.type_name, profile, ro);
    sub.summary.topic = t.name;
    sub.summary.type = t.type_name;
    ARGUS_INFO("recording '" << t.name << "' (" << t.type_name << ")");
    subs_.emplace(t.name, std::move(sub));
  }
}

size_t RecorderNode::drain() {
  size_t n = 0;
  dds::RawSample sample;
  dds::SampleMeta meta;
  for (auto& [topic, sub] : subs_) {
    while (sub.reader->take(sample, &meta)) {
      const auto log_time = static_cast<uint64_t>(log_clock_.at(meta.taken_monotonic_ns));
      std::optional<int64_t> stamp;
      if (sub.idl) stamp = idl::leading_stamp_ns(*sub.idl, sample.bytes);
      const auto publish_time = static_cast<uint64_t>(stamp.value_or(meta.source_timestamp_ns));
      ++sub.summary.stored;
      sub.summary.bytes += sample.bytes.size();
      if (buffer_) {
        buffer_->add({topic, sub.sequence++, log_time, publish_time, std::move(sample.bytes)});
        sample.bytes = {};
      } else {
        const int ch = channel_for(topic, sub);
        writer_->write(static_cast<uint16_t>(ch), sub.sequence++, log_time, publish_time, sample.bytes);
      }
      status_.add_in();
      ++n;
    }
  }
  return n;
}

void RecorderNode::write_snapshot(const std::string& reason) {
  const std::string path = snapshot_path(cfg_.output(), snapshots_++);
  open_file(path);
  std::map<std::string, uint64_t> stored;
  for (const BufferedSample& b : buffer_->samples()) {
    const int ch = channel_for(b.topic, subs_.at(b.topic));
    writer_->write(static_cast<uint16_t>(ch), b.sequence, b.log_time_ns, b.publish_time_ns, b.bytes);
    ++stored[b.topic];
  }
  const auto& samples = buffer_->samples();
  const double span_s =
      samples.empty() ? 0.0 : static_cast<double>(samples.back().log_time_ns - samples.front().log_time_ns) * 1e-9;
  writer_->add_metadata("argus.snapshot", {{"reason", reason},
                                           {"window_s", format::fixed(cfg_.snapshot_s(), 3)},
                                           {"span_s", format::fixed(span_s, 3)},
                                           {"messages", std::to_string(samples.size())},
                                           {"pushed_out", std::to_string(buffer_->pushed_out())}});
  close_file(&stored);
  ARGUS_INFO("snapshot " << path << ": " << samples.size() << " messages, " << format::fixed(span_s, 2) << " s ("
                         << reason << ")");
  status_.set_state(msg::SERVICE_RUNNING, "snapshot " + path + " written (" + reason + ")");
}

RecordSummary RecorderNode::run() {
  const auto start = Clock::now();
  auto last_discovery = Clock::time_point{};
  auto last_flush = Clock::now();
  const auto discovery_period = std::chrono::nanoseconds(time::s_to_ns(cfg_.discovery_period_s()));
  const auto flush_period = std::chrono::nanoseconds(time::s_to_ns(cfg_.flush_period_s()));
  status_.set_state(msg::SERVICE_RUNNING, "recording");
  (void)log_clock_.at(time::monotonic_ns());  // anchors the log times to the wall clock now
  try {
    for (;;) {
      const bool stopping = shutdown_.requested();
      if (const time::WallClock::Reading r = wall_watch_.now(); r.step) {
        file_steps_.emplace_back(log_clock_.at(time::monotonic_ns()), r.step->step_ns);
        status_.report_clock_step(*r.step);
      }
      const auto now = Clock::now();
      if (!stopping && now - last_discovery >= discovery_period) {
        last_discovery = now;
        discover();
      }
      const size_t got = drain();
      if (buffer_) {
        // Asked for a snapshot: by a signal, or by a RecordTrigger naming this recorder (or none).
        std::optional<std::string> reason;
        if (snapshot_signal_ != nullptr && snapshot_signal_->take() > 0) reason = "signal";
        msg::RecordTrigger t;
        while (trigger_->take(t)) {
          if (t.recorder().size() == 0 || t.recorder().to_string() == cfg_.name()) {
            reason = t.reason().size() == 0 ? std::string("record trigger") : t.reason().to_string();
          }
        }
        if (reason && !stopping) write_snapshot(*reason);
        if (stopping) {
          if (got == 0) break;
          continue;
        }
        if (got == 0) shutdown_.wait_for(5ms);
        continue;
      }
      if (now - last_flush >= flush_period) {
        // Chunks reach the disk at least every flush period: a kill -9 loses at most that.
        writer_->flush_chunk();
        last_flush = now;
      }
      const bool split_size = cfg_.split_size_mib() > 0 &&
                              writer_->stats().bytes_written + writer_->pending_bytes() >= cfg_.split_size_mib() << 20;
      const bool split_time = cfg_.split_duration_s() > 0 &&
                              now - file_started_ >= std::chrono::nanoseconds(time::s_to_ns(cfg_.split_duration_s()));
      if (!stopping && (split_size || split_time)) {
        close_file();
        ++part_;
        open_file(part_path(cfg_.output(), part_, true));
      }
      if (stopping) {
        // Take what already arrived, then finish the file.
        if (got == 0) break;
        continue;
      }
      if (got == 0) shutdown_.wait_for(5ms);
    }
    close_file();
  } catch (const Error& e) {
    summary_.error = e.what();
    ARGUS_ERROR(e.what());
    status_.set_state(msg::SERVICE_FAILED, e.what());
  }
  for (auto& [topic, sub] : subs_) {
    sub.summary.lost = sub.reader->dropped() + sub.reader->lost();
    summary_.topics.push_back(sub.summary);
  }
  summary_.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  summary_.clock_steps = status_.clock_steps();
  status_.set_state(msg::SERVICE_STOPPING, "recording finished");
  return summary_;
}

}  // namespace argus::recorder
