// argus-play: republishes a recording byte for byte under its original topic and type names.
//
//   argus-play run.mcap                       as recorded
//   argus-play run.mcap --rate 2 --loop       twice as fast, again and again
//   argus-play run.mcap --fast --topics camera/image --start-offset 10 --duration 5
//   argus-play run.mcap --lockstep tracker        one message at a time, as the tracker finishes
//   argus-play run.mcap --start-paused            then type: step 5 / resume / pause

#include <iostream>

#include "common/app/service_cli.hpp"
#include "common/app/shutdown.hpp"
#include "common/core/log.hpp"
#include "common/dds/participant.hpp"
#include "services/replay/node.hpp"

int main(int argc, char** argv) {
  const std::string binary = "argus-play";
  argus::log::set_service_name(binary);
  argus::app::ServiceCli cli(binary, "Republishes a recording (MCAP) byte for byte under its "
                                     "original topic and type names.");
  std::vector<std::string> inputs;
  cli.app().add_option("inputs", inputs, "Recordings (.mcap), played as one timeline; or set 'input' in the config");
  std::vector<std::string> topics;
  cli.app().add_option("--topics", topics, "Topics to replay (default: all)");
  cli.add_config_option("--rate", "rate", "Recorded seconds per wall second");
  cli.add_config_flag("--fast", "fast", "As fast as possible");
  cli.add_config_flag("--loop", "loop", "Start again at the end");
  cli.add_config_option("--start-offset", "start_offset_s", "Skip the first S seconds");
  cli.add_config_option("--duration", "duration_s", "Play S seconds");
  cli.add_config_option("--regex", "include_regex", "Also replay topics matching this expression");
  cli.add_config_option("--exclude", "exclude_regex", "Never replay topics matching this expression");
  cli.add_config_option("--delay", "delay_s", "Wait S seconds for subscribers before the first message");
  std::vector<std::string> lockstep;
  cli.app().add_option("--lockstep", lockstep,
                       "Lockstep: release each message only after these services (their `name`, "
                       "in LOCKSTEP mode) reported finishing what they read; as fast as they allow");
  cli.add_config_option("--lockstep-timeout", "lockstep_timeout_s",
                        "Give up (exit 1) when a lockstep service is silent this long [s]");
  cli.add_config_flag("--start-paused", "start_paused",
                      "Start paused; control on stdin: 'step [N]', 'resume', 'pause' (Enter after each)");
  cli.app().footer("Control on stdin while playing: pause | resume | step [N] | a line with a space "
                   "toggles.\nExit codes: 0 played, 1 stopped early (lockstep timeout, DDS error), "
                   "2 bad usage.");
  if (const auto code = cli.parse(argc, argv)) return *code;
  return argus::app::run_main(binary, [&] {
    argus::config::ReplayConfig cfg;
    argus::config::LoadedConfig loaded;
    if (cli.load(&cfg, &loaded)) return 0;
    if (!inputs.empty()) {
      cfg.set_input(inputs.front());
      cfg.clear_more_inputs();
      for (size_t i = 1; i < inputs.size(); ++i) cfg.add_more_inputs(inputs[i]);
    }
    for (const auto& t : topics) cfg.add_topics(t);
    for (const auto& l : lockstep) cfg.add_lockstep_services(l);
    loaded.check(!cfg.input().empty(), "input", "name the recording to play");
    argus::log::set_service_name(cfg.name());
    const uint32_t domain = argus::dds::resolve_domain(cli.domain_flag(), cfg.dds().domain_id());
    argus::app::ShutdownSignal shutdown;
    argus::replay::PlaySummary summary;
    {
      argus::replay::ReplayNode node(cfg, domain, shutdown);
      summary = node.run();
    }
    std::cout << argus::replay::format_summary(summary) << std::flush;
    if (!summary.failure.empty()) {
      ARGUS_ERROR(summary.failure);
      return 1;
    }
    return 0;
  });
}
