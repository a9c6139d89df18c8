#pragma once
// `argus monitor`: one terminal screen of a running system, refreshed (what cyber_monitor is
// for Apollo): every topic's rate, bandwidth, write-to-receipt latency and the samples this
// monitor missed, and every service's status. The screen is made by a pure function of a
// snapshot, so it is tested without a terminal.

#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "common/app/shutdown.hpp"

namespace argus::introspect {

struct TopicRow {
  std::string topic, type;
  int writers = 0, readers = 0;
  double rate_hz = 0, mb_per_s = 0;
  double latency_ms = -1;      ///< mean DDS write -> receipt over the interval; -1 = no sample
  uint64_t messages = 0;       ///< since the monitor started
  uint64_t missed = 0;         ///< writer sequence numbers the monitor did not receive (best effort)
};

struct ServiceRow {
  std::string service, state, text;
  uint32_t pid = 0;
  uint64_t messages_in = 0, messages_out = 0, input_errors = 0, dropped = 0;
  double age_s = 0;            ///< since its last status
};

struct MonitorSnapshot {
  uint32_t domain = 0;
  std::string clock;           ///< wall time of the snapshot, HH:MM:SS
  std::vector<TopicRow> topics;
  std::vector<ServiceRow> services;
};

/// The screen: a title line, the topic table, the service table; lines cut at `width` columns.
[[nodiscard]] std::string render_monitor(const MonitorSnapshot& s, size_t width = 160);

struct MonitorOptions {
  uint32_t domain = 0;
  double refresh_s = 1.0;
  bool once = false;           ///< listen for `settle_s`, print one screen (or JSON), exit
  double settle_s = 3.0;
  bool json = false;           ///< with --once: the snapshot as JSON
};

/// Runs the monitor until a signal or 'q' on a terminal's stdin.
int run_monitor(const MonitorOptions& options, app::ShutdownSignal& shutdown, std::ostream& out);

}  // namespace argus::introspect
