#include "services/replay/node.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <set>
#include <sstream>

#include "common/app/service_cli.hpp"
#include "common/core/error.hpp"
#include "common/core/log.hpp"
#include "common/core/time.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/record/recording_reader.hpp"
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
  if (s.step_reports > 0) out << "  lockstep: " << s.step_reports << " step reports\n";
  if (s.time_steps_back > 0) {
    out << "  the recorded time went back " << s.time_steps_back
        << " times (a wall clock stepped while recording): playback went on from each step\n";
  }
  for (const auto& p : s.problems) out << "  recording problem: " << p << "\n";
  if (!s.failure.empty()) out << "  STOPPED EARLY: " << s.failure << "\n";
  return out.str();
}

namespace {
dds::ParticipantOptions options(const config::ReplayConfig& cfg, uint32_t domain,
                                const std::string& suffix,
                                eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr) {
  return app::participant_options(cfg.dds(), domain, cfg.name() + suffix, listener);
}

bool lockstep(const config::ReplayConfig& cfg) { return cfg.lockstep_services_size() > 0; }


}  // namespace

ReplayNode::ReplayNode(const config::ReplayConfig& cfg, uint32_t domain,
                       app::ShutdownSignal& shutdown)
    : cfg_(cfg),
      shutdown_(shutdown),
      filter_({cfg.topics().begin(), cfg.topics().end()}, cfg.include_regex(), cfg.exclude_regex()),
      control_(cfg.start_paused()),
      typed_participant_(options(cfg, domain, "", &monitor_)),
      status_(typed_participant_, cfg.name(), cfg.dds().status_period_s()),
      raw_participant_(options(cfg, domain, "_raw")) {
  if (cfg_.clock_period_s() > 0) {
    clock_writer_ = std::make_unique<dds::Writer<msg::ClockPubSubType>>(
        typed_participant_, topics::kClock, qos::kStateStream);
  }
  clock_msg_.rate(cfg_.fast() || lockstep(cfg_) ? 0.0 : cfg_.rate());
  if (lockstep(cfg_)) {
    if (cfg_.has_rate()) ARGUS_WARN("lockstep plays as fast as the services allow: rate is ignored");
    lockstep_ = std::make_unique<dds::LockstepMaster>(
        typed_participant_,
        std::vector<std::string>(cfg_.lockstep_services().begin(), cfg_.lockstep_services().end()),
        cfg_.lockstep_timeout_s());
  }
  // A first look at the records outside chunks: argus recordings keep schemas and channels
  // there, so the writers exist (and subscribers can match) before the first message.
  for (const auto& file : inputs()) {
    std::map<uint16_t, std::string> schema_names;
    record::ScanVisitor look;
    look.skip_chunks = true;
    look.on_schema = [&](const record::SchemaRecord& s) { schema_names[s.id] = s.name; };
    look.on_channel = [&](const record::ChannelRecord& c) {
      const auto it = c.metadata.find("dds_type");
      (void)writer_for(c.topic, it != c.metadata.end() ? it->second : schema_names[c.schema_id], c.message_encoding);
    };
    (void)record::scan_mcap(file, look);
  }
  status_.set_state(msg::SERVICE_READY, "replaying " + cfg_.input());
}

ReplayNode::~ReplayNode() {
  stop_control_ = true;
  if (control_thread_.joinable()) control_thread_.join();
  writers_.clear();  // before the participant that owns them
}

std::vector<std::string> ReplayNode::inputs() const {
  std::vector<std::string> all{cfg_.input()};
  all.insert(all.end(), cfg_.more_inputs().begin(), cfg_.more_inputs().end());
  return all;
}

dds::RawWriter* ReplayNode::writer_for(const std::string& topic, const std::string& type,
                                       const std::string& encoding) {
  if (auto it = writers_.find(topic); it != writers_.end()) {
    if (it->second && types_[topic] != type) {
      ARGUS_WARN("'" << topic << "' is " << type << " here but " << types_[topic]
                     << " in an earlier file: these messages are not replayed");
      return nullptr;
    }
    return it->second.get();
  }
  auto& w = writers_[topic];
  types_[topic] = type;
  if (type.empty() || encoding != "cdr") {
    ARGUS_WARN("channel '" << topic << "' (" << encoding << ") has no DDS type or is not CDR: not replayed");
  } else if (filter_.selected(topic)) {
    w = std::make_unique<dds::RawWriter>(raw_participant_, topic, type, cfg_.qos_profile());
    ARGUS_INFO("replaying '" << topic << "' (" << type << ")");
  }
  return w.get();
}

void ReplayNode::publish_clock(int64_t stamp_ns) {
  if (!clock_writer_) return;
  clock_msg_.stamp_ns(stamp_ns);
  clock_msg_.paused(control_.paused());
  clock_writer_->write(clock_msg_);
}

std::string ReplayNode::start_lockstep() {
  // Ready = READY on system/status, and discovery shows a reader of some replayed topic in
  // each service, matched by our writer. Then the gate learns who reads what.
  std::map<std::string, std::set<std::string>> reads;
  const auto readers_known = [&](const std::set<std::string>&) {
    reads.clear();
    std::map<std::string, int> readers;  // lockstep readers per replayed topic
    for (const auto& t : monitor_.topics()) {
      if (const auto w = writers_.find(t.name); w == writers_.end() || !w->second) continue;  // not replayed
      for (const auto& svc : lockstep_->gate().services()) {
        for (const auto& p : t.reader_participants) {
          if (dds::LockstepMaster::participant_of(p, svc)) {
            reads[svc].insert(t.name);
            ++readers[t.name];
          }
        }
      }
    }
    for (const auto& svc : lockstep_->gate().services()) {
      if (reads[svc].empty()) return false;
    }
    for (const auto& [topic, n] : readers) {
      if (writers_.at(topic)->matched() < n) return false;
    }
    return true;
  };
  const std::string why = lockstep_->wait_ready([&] { return shutdown_.requested(); }, readers_known);
  if (!why.empty()) {
    std::string idle;
    for (const auto& svc : lockstep_->gate().services()) {
      if (reads[svc].empty()) idle += " '" + svc + "'";
    }
    return idle.empty() ? why : why + " (reading none of the replayed topics:" + idle + ")";
  }
  for (const auto& [svc, topics] : reads) {
    for (const auto& t : topics) {
      lockstep_->gate().add_reader(svc, t);
      ARGUS_INFO("lockstep: waiting for '" << svc << "' after every message on '" << t << "'");
    }
  }
  return "";
}

void ReplayNode::play_once(PlaySummary& s) {
  PlaybackClock clock(cfg_.rate(), cfg_.fast() || lockstep(cfg_));
  std::optional<uint64_t> origin;
  const auto offset_ns = static_cast<uint64_t>(time::s_to_ns(cfg_.start_offset_s()));
  const auto duration_ns = static_cast<uint64_t>(time::s_to_ns(cfg_.duration_s()));
  const auto clock_period = time::s_to_ns(cfg_.clock_period_s());
  int64_t next_clock = 0;
  bool done = false;
  dds::RawSample sample;
  uint64_t control_changes = control_.changes();
  const auto stop = [&] { return done || shutdown_.requested(); };

  const auto handle = [&](const record::RecordedMessage& m) {
    if (stop()) return;
    if (!origin) origin = m.log_time_ns;
    const uint64_t rel = m.log_time_ns > *origin ? m.log_time_ns - *origin : 0;
    dds::RawWriter* writer = writer_for(m.topic->topic, m.topic->type, m.topic->message_encoding);
    if (rel < offset_ns || writer == nullptr) {
      ++s.skipped;
      return;
    }
    if (duration_ns > 0 && rel > offset_ns + duration_ns) {
      done = true;
      return;
    }
    // Pause and step: tell the clock's readers once per change, then wait for the turn.
    if (control_.paused() && control_changes != control_.changes()) {
      control_changes = control_.changes();
      publish_clock(static_cast<int64_t>(m.log_time_ns));
    }
    const PlaybackControl::Turn turn = control_.wait_turn(stop);
    if (!turn.go) return;
    if (!clock.started() || turn.was_waiting) clock.rebase(m.log_time_ns, time::monotonic_ns());
    if (clock.rebase_if_stepped_back(m.log_time_ns, time::monotonic_ns())) {
      if (s.time_steps_back++ == 0) {
        ARGUS_WARN("the recorded time goes back here (a wall clock stepped while recording?): "
                   "playback goes on from this message; further steps are counted");
      }
    }
    if (lockstep_) {
      if (auto why = lockstep_->wait_caught_up(stop); !why.empty()) {
        s.failure = why;
        done = true;
        return;
      }
      if (stop()) return;  // stopped while waiting: this message is not published
    } else {
      const int64_t wait = clock.due_ns(m.log_time_ns) - time::monotonic_ns();
      if (wait > 0 && shutdown_.wait_for(std::chrono::nanoseconds(wait))) return;
    }
    // Lockstep: the clock announces every step; otherwise at its period.
    if (lockstep_ || time::monotonic_ns() >= next_clock) {
      next_clock = time::monotonic_ns() + clock_period;
      publish_clock(static_cast<int64_t>(m.log_time_ns));
    }
    sample.bytes.assign(m.data.begin(), m.data.end());
    if (writer->write(sample)) {
      ++s.published;
      ++s.per_topic[m.topic->topic];
      status_.add_out();
      if (lockstep_) lockstep_->gate().on_release(m.topic->topic);
    } else {
      ++s.failed;
    }
  };
  // Every input through the typed reader, each in its file order (a recording whose log times
  // step back is played as written, paced across the step), the inputs merged by log time
  // (ties: the earlier file first).
  record::ReadOptions ro;
  ro.models = false;
  ro.log_time_order = false;
  record::MergedReader merged(inputs(), ro);
  record::RecordedMessage m;
  while (!stop() && merged.next(m)) handle(m);
  if (s.loops == 0) {
    for (size_t i = 0; i < merged.size(); ++i) {
      for (const auto& p : merged.reader(i).report().problems) {
        s.problems.push_back(merged.size() > 1 ? inputs()[i] + ": " + p : p);
      }
    }
  }
  // Lockstep: the last messages count too.
  if (lockstep_ && s.failure.empty() && !shutdown_.requested()) {
    s.failure = lockstep_->wait_caught_up([&] { return shutdown_.requested(); });
  }
  if (lockstep_) s.step_reports = lockstep_->reports();
}

void ReplayNode::read_control() {
  std::string pending;
  char buf[256];
  while (!stop_control_) {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    const int r = ::poll(&p, 1, 100);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 || (r > 0 && (p.revents & (POLLERR | POLLNVAL)) != 0)) return;
    if (r == 0) continue;
    const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
    if (n <= 0) {
      // End of input (/dev/null under the launcher, or the end of a pipe): a last command
      // without its newline still counts.
      if (!pending.empty()) pending += '\n';
    } else {
      pending.append(buf, static_cast<size_t>(n));
    }
    for (auto eol = pending.find('\n'); eol != std::string::npos; eol = pending.find('\n')) {
      const std::string line = pending.substr(0, eol);
      pending.erase(0, eol + 1);
      std::string error;
      if (const auto c = parse_control_command(line, &error)) {
        control_.apply(*c);
        const std::string what = !control_.paused() ? std::string("resumed")
                                 : c->kind == ControlCommand::Kind::kStep ? "step " + std::to_string(c->count)
                                                                          : std::string("paused");
        ARGUS_INFO(what);
      } else {
        ARGUS_WARN("control: " << error);
      }
    }
    if (n <= 0) return;
  }
}

PlaySummary ReplayNode::run() {
  PlaySummary s;
  if (cfg_.delay_s() > 0 && shutdown_.wait_for(std::chrono::nanoseconds(time::s_to_ns(cfg_.delay_s())))) {
    return s;
  }
  control_thread_ = std::thread([this] { read_control(); });
  if (lockstep_) {
    s.failure = start_lockstep();
    if (!s.failure.empty()) return s;
  }
  if (cfg_.start_paused()) ARGUS_INFO("paused: type 'step [N]' or 'resume' (and Enter)");
  status_.set_state(msg::SERVICE_RUNNING, "replaying " + cfg_.input());
  const auto start = Clock::now();
  for (;;) {
    play_once(s);
    if (!cfg_.loop() || shutdown_.requested() || s.published == 0 || !s.failure.empty()) break;
    ++s.loops;
  }
  s.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  // Reliable readers get the last messages before the writers go.
  for (auto& [topic, w] : writers_) {
    if (w) w->wait_for_acknowledgments(std::chrono::milliseconds(2000));
  }
  status_.set_state(msg::SERVICE_STOPPING, "replay finished");
  return s;
}

}  // namespace argus::replay
