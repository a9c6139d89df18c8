// argus-surveillance: the surveillance tracker of seed 001 §2.1 on the fixed wide-angle camera:
// motion blobs, α-β tracks, ground positions, critical-area intrusions. One TrackList per
// camera frame, one ZoneEvent per intrusion or exit.
//
//   argus-surveillance --config deploy/surveillance_vtest/surveillance.pbtxt
//   argus-surveillance --topic camera/image --set dds.time_mode=LOCKSTEP   (behind argus-play)

#include <iostream>

#include "common/app/service_cli.hpp"
#include "common/app/shutdown.hpp"
#include "common/core/log.hpp"
#include "services/surveillance_tracker/config.hpp"
#include "services/surveillance_tracker/node.hpp"

int main(int argc, char** argv) {
  const std::string binary = "argus-surveillance";
  argus::log::set_service_name(binary);
  argus::app::ServiceCli cli(binary, "Surveillance tracker (seed 001 §2.1): motion blobs, alpha-beta tracks, "
                                     "ground plane and critical-area intrusions from the wide camera.");
  cli.add_config_option("--topic", "image_topic", "Image topic of the wide camera");
  if (const auto code = cli.parse(argc, argv)) return *code;
  return argus::app::run_main(binary, [&] {
    argus::config::SurveillanceTrackerConfig cfg;
    argus::config::LoadedConfig loaded;
    if (cli.load(&cfg, &loaded)) return 0;
    argus::surveillance::check_config(cfg, loaded);
    argus::log::set_service_name(cfg.name());
    const uint32_t domain = argus::dds::resolve_domain(cli.domain_flag(), cfg.dds().domain_id());
    argus::app::ShutdownSignal shutdown;  // before any DDS thread exists
    argus::surveillance::SurveillanceSummary summary;
    {
      argus::surveillance::SurveillanceNode node(cfg, domain, shutdown);
      summary = node.run();
    }  // participant deleted here: its /dev/shm files go with it
    std::cout << argus::surveillance::format_summary(summary) << std::flush;
    return 0;
  });
}
