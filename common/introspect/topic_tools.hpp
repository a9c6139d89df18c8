#pragma once
// `argus topic list | echo | hz`: looking at a running system from the outside. Each tool
// joins the domain with its own participant, learns topics and types from discovery, and
// takes samples raw (any type) with best-effort readers that never slow a writer down.

#include <cstdint>
#include <ostream>
#include <string>

#include "common/app/shutdown.hpp"
#include "common/idl/cdr_json.hpp"

namespace argus::introspect {

struct ListOptions {
  uint32_t domain = 0;
  double wait_s = 2.0;  ///< how long to listen to discovery
  bool json = false;
};
/// Prints the topics with their types, writers and readers. Returns the exit code.
int list_topics(const ListOptions& options, app::ShutdownSignal& shutdown, std::ostream& out);

struct EchoOptions {
  uint32_t domain = 0;
  std::string topic;
  uint64_t count = 0;        ///< exit after this many messages (0 = until a signal)
  double wait_s = 10.0;      ///< how long to wait for a writer of the topic
  idl::JsonOptions json;
};
/// Prints each message of `topic` as one line of JSON. Exit code 1 if no writer appeared.
int echo_topic(const EchoOptions& options, app::ShutdownSignal& shutdown, std::ostream& out);

struct HzOptions {
  uint32_t domain = 0;
  std::string topic;
  size_t window = 100;
  double print_period_s = 1.0;
  uint64_t count = 0;    ///< exit after this many messages (0 = until a signal)
  double wait_s = 10.0;
};
/// Prints the rate of `topic` every print period. Exit code 1 if no writer appeared.
int hz_topic(const HzOptions& options, app::ShutdownSignal& shutdown, std::ostream& out);

}  // namespace argus::introspect
