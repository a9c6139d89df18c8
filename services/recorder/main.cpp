// argus-record: records DDS topics raw into MCAP files.
//
//   argus-record -o run.mcap                       every topic
//   argus-record -o run.mcap --topics camera/image system/status
//   argus-record -o run.mcap --regex 'camera/.*' --exclude '.*/camera_info'
//   argus-record -o run.mcap --snapshot-seconds 30   then: kill -USR1 <pid> or argus bag snapshot

#include <csignal>
#include <iostream>

#include "common/app/service_cli.hpp"
#include "common/app/shutdown.hpp"
#include "common/core/log.hpp"
#include "common/dds/participant.hpp"
#include "services/recorder/node.hpp"

int main(int argc, char** argv) {
  const std::string binary = "argus-record";
  argus::log::set_service_name(binary);
  argus::app::ServiceCli cli(binary, "Records DDS topics raw (CDR bytes, verbatim) into MCAP files "
                                     "that the official MCAP tools read.");
  cli.add_config_option("-o,--output", "output", "Output file (.mcap)");
  std::vector<std::string> topics;
  cli.app().add_option("--topics", topics, "Topics to record (default: all)");
  cli.add_config_option("--regex", "include_regex", "Also record topics matching this expression");
  cli.add_config_option("--exclude", "exclude_regex", "Never record topics matching this expression");
  cli.add_config_option("--compression", "compression", "zstd, lz4 or none");
  cli.add_config_option("--split-size", "split_size_mib", "Start a new file every N MiB");
  cli.add_config_option("--split-duration", "split_duration_s", "Start a new file every S seconds");
  cli.add_config_option("--snapshot-seconds", "snapshot_s",
                        "Keep the last S seconds in memory; write them to <stem>_snapshot_NNN.mcap on SIGUSR1, "
                        "a system/record_trigger sample or `argus bag snapshot`");
  if (const auto code = cli.parse(argc, argv)) return *code;
  return argus::app::run_main(binary, [&] {
    argus::config::RecorderConfig cfg;
    argus::config::LoadedConfig loaded;
    if (cli.load(&cfg, &loaded)) return 0;
    for (const auto& t : topics) cfg.add_topics(t);
    loaded.check(!cfg.output().empty(), "output", "must name a file");
    argus::log::set_service_name(cfg.name());
    const uint32_t domain = argus::dds::resolve_domain(cli.domain_flag(), cfg.dds().domain_id());
    // First, before any other thread (the stop signals' own thread included): every thread then
    // has SIGUSR1 blocked, and it reaches the snapshot instead of ending the process.
    argus::app::SignalEvent snapshot_signal(SIGUSR1);
    argus::app::ShutdownSignal shutdown;
    argus::recorder::RecordSummary summary;
    {
      argus::recorder::RecorderNode node(cfg, domain, shutdown, &snapshot_signal);
      summary = node.run();
    }
    std::cout << argus::recorder::format_summary(summary) << std::flush;
    return summary.error.empty() ? 0 : 1;
  });
}
