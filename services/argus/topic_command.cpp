// argus topic list | echo | hz (common/introspect does the work).

#include <iostream>

#include "common/app/shutdown.hpp"
#include "common/dds/participant.hpp"
#include "common/introspect/topic_tools.hpp"
#include "services/argus/commands.hpp"

namespace argus::cli {

Command add_topic(CLI::App& app) {
  app.require_subcommand(1);
  struct Options {
    std::optional<uint32_t> domain;
    introspect::ListOptions list;
    introspect::EchoOptions echo;
    introspect::HzOptions hz;
    bool full = false;
  };
  auto o = std::make_shared<Options>();
  auto* list = app.add_subcommand("list", "Topics with their types, publishers and subscribers");
  auto* echo = app.add_subcommand("echo", "Print each message of a topic as one line of JSON");
  auto* hz = app.add_subcommand("hz", "Print the rate of a topic every second");
  for (auto* sub : {list, echo, hz}) {
    sub->add_option("--domain", o->domain, "DDS domain (default: ARGUS_DOMAIN, else 0)")
        ->check(CLI::Range(0, 232));
  }
  list->add_option("--wait", o->list.wait_s, "Seconds to listen to discovery")->capture_default_str();
  list->add_flag("--json", o->list.json, "JSON output for scripts");
  echo->add_option("topic", o->echo.topic, "Topic name")->required();
  echo->add_option("--count,-n", o->echo.count, "Exit after N messages");
  echo->add_option("--wait", o->echo.wait_s, "Seconds to wait for a writer")->capture_default_str();
  echo->add_flag("--full", o->full, "Print byte sequences in full (images are large)");
  hz->add_option("topic", o->hz.topic, "Topic name")->required();
  hz->add_option("--window", o->hz.window, "Arrivals the rate is computed over")->capture_default_str();
  hz->add_option("--count,-n", o->hz.count, "Exit after N messages");
  hz->add_option("--wait", o->hz.wait_s, "Seconds to wait for a writer")->capture_default_str();
  return [o, list, echo, hz]() -> int {
    const uint32_t domain = dds::resolve_domain(o->domain, 0);
    app::ShutdownSignal shutdown;  // before any DDS thread: Ctrl-C stops cleanly
    if (list->parsed()) {
      o->list.domain = domain;
      return introspect::list_topics(o->list, shutdown, std::cout);
    }
    if (echo->parsed()) {
      o->echo.domain = domain;
      if (o->full) o->echo.json.max_bytes_inline = 0;
      return introspect::echo_topic(o->echo, shutdown, std::cout);
    }
    o->hz.domain = domain;
    (void)hz;
    return introspect::hz_topic(o->hz, shutdown, std::cout);
  };
}

}  // namespace argus::cli
