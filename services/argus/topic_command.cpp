// argus topic list | echo | hz | pub | info | delay | bw (common/introspect does the work).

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
    introspect::PubOptions pub;
    introspect::InfoOptions info;
    introspect::StatsOptions delay, bw;
    bool full = false;
  };
  auto o = std::make_shared<Options>();
  auto* list = app.add_subcommand("list", "Topics with their types, publishers and subscribers");
  auto* echo = app.add_subcommand("echo", "Print each message of a topic as one line of JSON (or CSV)");
  auto* hz = app.add_subcommand("hz", "Print the rate of a topic every second");
  auto* pub = app.add_subcommand("pub", "Publish a sample of the topic's type from its field values");
  auto* info = app.add_subcommand("info", "Writers and readers of a topic, their QoS, who cannot match whom");
  auto* delay = app.add_subcommand("delay", "Latency: header stamp to receipt, and the writer's write to receipt");
  auto* bw = app.add_subcommand("bw", "Bandwidth and sample sizes of a topic");
  for (auto* sub : {list, echo, hz, pub, info, delay, bw}) {
    sub->add_option("--domain", o->domain, "DDS domain (default: ARGUS_DOMAIN, else 0)")
        ->check(CLI::Range(0, 232));
  }
  list->add_option("--wait", o->list.wait_s, "Seconds to listen to discovery")->capture_default_str();
  list->add_flag("--json", o->list.json, "JSON output for scripts");
  echo->add_option("topic", o->echo.topic, "Topic name")->required();
  echo->add_option("--count,-n", o->echo.count, "Exit after N messages");
  echo->add_option("--wait", o->echo.wait_s, "Seconds to wait for a writer")->capture_default_str();
  echo->add_flag("--full", o->full, "Print byte sequences in full (images are large)");
  echo->add_option("--field", o->echo.field, "Print only this field: header.stamp_ns, tracks[0].id, ...");
  echo->add_flag("--csv", o->echo.csv, "Flat columns (header line from the first sample) for a plot or a spreadsheet");
  echo->add_flag("--no-arrays", o->echo.no_arrays, "Leave arrays and byte sequences (pixels) out");
  echo->footer("Example: argus topic echo surveillance/tracks --field confirmed --csv -n 100 > confirmed.csv");
  hz->add_option("topic", o->hz.topic, "Topic name")->required();
  hz->add_option("--window", o->hz.window, "Arrivals the rate is computed over")->capture_default_str();
  hz->add_option("--count,-n", o->hz.count, "Exit after N messages");
  hz->add_option("--wait", o->hz.wait_s, "Seconds to wait for a writer")->capture_default_str();
  pub->add_option("topic", o->pub.topic, "Topic name")->required();
  pub->add_option("sample", o->pub.sample, "The sample: JSON or YAML flow ('{x: 1, name: a}'); fields left out are 0")
      ->required();
  pub->add_option("--type", o->pub.type, "IDL type (default: the type discovery reports for the topic)");
  pub->add_option("--rate,-r", o->pub.rate_hz, "Samples per second")->capture_default_str();
  pub->add_flag("--once,-1", o->pub.once, "One sample (after a reader matched), acknowledged, then exit");
  pub->add_option("--count,-n", o->pub.count, "Exit after N samples");
  pub->add_option("--wait-matched", o->pub.wait_matched, "Readers to wait for before the first sample "
                                                         "(default: 1 with --once, else 0)");
  pub->add_option("--wait", o->pub.wait_s, "Seconds to wait for the type and the readers")->capture_default_str();
  pub->footer("Example: argus topic pub head/command '{mode: JOINT_POSITION, pan: 0.1}' --once\n"
              "Writes through a reliable, transient-local writer: every kind of reader matches it.");
  info->add_option("topic", o->info.topic, "Topic name")->required();
  info->add_flag("-v,--verbose", o->info.verbose, "Every writer and reader with its QoS");
  info->add_flag("--json", o->info.json, "JSON output for scripts");
  info->add_option("--wait", o->info.wait_s, "Seconds to listen to discovery")->capture_default_str();
  info->footer("Exit code 1 when a writer and a reader of the topic cannot match (the policy is named).");
  for (auto [sub, so] : {std::pair{delay, &o->delay}, std::pair{bw, &o->bw}}) {
    sub->add_option("topic", so->topic, "Topic name")->required();
    sub->add_option("--window", so->window, "Samples the figures are computed over")->capture_default_str();
    sub->add_option("--count,-n", so->count, "Exit after N messages");
    sub->add_option("--wait", so->wait_s, "Seconds to wait for a writer")->capture_default_str();
    sub->add_flag("--json", so->json, "One JSON object per print");
  }
  delay->footer("Stamps in simulation time (lockstep scenarios) are named so; the DDS write-to-receive delay is\n"
                "always shown.");
  return [o, list, echo, hz, pub, info, delay, bw]() -> int {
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
    if (pub->parsed()) {
      o->pub.domain = domain;
      return introspect::pub_topic(o->pub, shutdown, std::cout);
    }
    if (info->parsed()) {
      o->info.domain = domain;
      return introspect::info_topic(o->info, shutdown, std::cout);
    }
    if (delay->parsed()) {
      o->delay.domain = domain;
      return introspect::delay_topic(o->delay, shutdown, std::cout);
    }
    if (bw->parsed()) {
      o->bw.domain = domain;
      return introspect::bw_topic(o->bw, shutdown, std::cout);
    }
    o->hz.domain = domain;
    (void)hz;
    return introspect::hz_topic(o->hz, shutdown, std::cout);
  };
}

}  // namespace argus::cli
