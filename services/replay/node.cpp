#include "services/replay/node.hpp"

#include <sstream>

#include "common/app/service_cli.hpp"
#include "common/core/error.hpp"
#include "common/core/log.hpp"
#include "common/core/time.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/topics.hpp"

namespace argus::replay {
using Clock = std::chrono::steady_clock;

std::string format_summary(const PlaySummary& s) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << "argus-play: published " << s.published << " messages of " << s.per_topic.size()
      << " topics in " << s.elapsed_s << " s";
  if (s.loops > 0) out << " (" << s.loops << " loops)";
  out << ", " << s.skipped << " skipped, " << s.failed << " failed\n";
  for (const auto& [topic, n] : s.per_topic) out << "  " << topic << ": " << n << "\n";
  for (const auto& p : s.problems) out << "  recording problem: " << p << "\n";
  return out.str();
}

namespace {
dds::ParticipantOptions options(const config::ReplayConfig& cfg, uint32_t domain,
                                const std::string& suffix) {
  return app::participant_options(cfg.dds(), domain, cfg.name() + suffix);
}
}  // namespace

ReplayNode::ReplayNode(const config::ReplayConfig& cfg, uint32_t domain,
                       app::ShutdownSignal& shutdown)
    : cfg_(cfg),
      shutdown_(shutdown),
      filter_({cfg.topics().begin(), cfg.topics().end()}, cfg.include_regex(), cfg.exclude_regex()),
      typed_participant_(options(cfg, domain, "")),
      status_(typed_participant_, cfg.name(), cfg.dds().status_period_s()),
      raw_participant_(options(cfg, domain, "_raw")) {
  if (cfg_.clock_period_s() > 0) {
    clock_writer_ = std::make_unique<dds::Writer<msg::ClockPubSubType>>(
        typed_participant_, topics::kClock, qos::kStateStream);
  }
  // A first look at the records outside chunks: argus recordings keep schemas and channels
  // there, so the writers exist (and subscribers can match) before the first message.
  record::ScanVisitor look;
  look.skip_chunks = true;
  look.on_schema = [&](const record::SchemaRecord& s) { schema_names_[s.id] = s.name; };
  look.on_channel = [&](const record::ChannelRecord& c) { on_channel(c); };
  (void)record::scan_mcap(cfg_.input(), look);
  status_.set_state(msg::SERVICE_READY, "replaying " + cfg_.input());
}

ReplayNode::~ReplayNode() {
  channels_.clear();
  writers_.clear();  // before the participant that owns them
}

void ReplayNode::on_channel(const record::ChannelRecord& c) {
  if (channels_.count(c.id) != 0) return;
  Channel ch;
  ch.topic = c.topic;
  if (auto it = c.metadata.find("dds_type"); it != c.metadata.end()) {
    ch.type = it->second;
  } else if (auto s = schema_names_.find(c.schema_id); s != schema_names_.end()) {
    ch.type = s->second;
  }
  if (ch.type.empty() || c.message_encoding != "cdr") {
    ARGUS_WARN("channel '" << c.topic << "' (" << c.message_encoding
                           << ") has no DDS type or is not CDR: not replayed");
  } else if (filter_.selected(c.topic)) {
    auto& w = writers_[c.topic];
    if (!w) {
      w = std::make_unique<dds::RawWriter>(raw_participant_, c.topic, ch.type, cfg_.qos_profile());
      ARGUS_INFO("replaying '" << c.topic << "' (" << ch.type << ")");
    }
    ch.writer = w.get();
  }
  channels_.emplace(c.id, std::move(ch));
}

void ReplayNode::play_once(PlaySummary& s) {
  PlaybackClock clock(cfg_.rate(), cfg_.fast());
  std::optional<uint64_t> origin;
  const auto offset_ns = static_cast<uint64_t>(time::s_to_ns(cfg_.start_offset_s()));
  const auto duration_ns = static_cast<uint64_t>(time::s_to_ns(cfg_.duration_s()));
  const auto clock_period = time::s_to_ns(cfg_.clock_period_s());
  int64_t next_clock = 0;
  bool done = false;
  dds::RawSample sample;
  msg::Clock clock_msg;
  clock_msg.rate(cfg_.fast() ? 0.0 : cfg_.rate());

  record::ScanVisitor v;
  v.on_schema = [&](const record::SchemaRecord& sc) { schema_names_[sc.id] = sc.name; };
  v.on_channel = [&](const record::ChannelRecord& c) { on_channel(c); };
  v.keep_going = [&] { return !done && !shutdown_.requested(); };
  v.on_message = [&](const record::MessageView& m) {
    if (done || shutdown_.requested()) return;
    if (!origin) origin = m.log_time_ns;
    const uint64_t rel = m.log_time_ns > *origin ? m.log_time_ns - *origin : 0;
    const auto it = channels_.find(m.channel_id);
    if (rel < offset_ns || it == channels_.end() || it->second.writer == nullptr) {
      ++s.skipped;
      return;
    }
    if (duration_ns > 0 && rel > offset_ns + duration_ns) {
      done = true;
      return;
    }
    if (!clock.started()) clock.start(m.log_time_ns, time::monotonic_ns());
    const int64_t due = clock.due_ns(m.log_time_ns);
    const int64_t wait = due - time::monotonic_ns();
    if (wait > 0 && shutdown_.wait_for(std::chrono::nanoseconds(wait))) return;
    sample.bytes.assign(m.data.begin(), m.data.end());
    if (it->second.writer->write(sample)) {
      ++s.published;
      ++s.per_topic[it->second.topic];
      status_.add_out();
    } else {
      ++s.failed;
    }
    if (clock_writer_ && time::monotonic_ns() >= next_clock) {
      next_clock = time::monotonic_ns() + clock_period;
      clock_msg.stamp_ns(static_cast<int64_t>(m.log_time_ns));
      clock_writer_->write(clock_msg);
    }
  };
  const record::ScanReport r = record::scan_mcap(cfg_.input(), v);
  if (s.loops == 0) s.problems = r.problems;
}

PlaySummary ReplayNode::run() {
  PlaySummary s;
  if (cfg_.delay_s() > 0 && shutdown_.wait_for(std::chrono::nanoseconds(time::s_to_ns(cfg_.delay_s())))) {
    return s;
  }
  status_.set_state(msg::SERVICE_RUNNING, "replaying " + cfg_.input());
  const auto start = Clock::now();
  for (;;) {
    play_once(s);
    if (!cfg_.loop() || shutdown_.requested() || s.published == 0) break;
    ++s.loops;
  }
  s.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  // Reliable readers get the last messages before the writers go.
  for (auto& [topic, w] : writers_) w->native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  status_.set_state(msg::SERVICE_STOPPING, "replay finished");
  return s;
}

}  // namespace argus::replay
