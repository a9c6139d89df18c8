// argus-gaze: the binocular tracker of seed 001 §2.2-2.4 and §3 on the stereo head: saccade to
// the surveillance tracker's intruder, fixation, smooth pursuit, vergence and depth, lens
// control, cross-check. Head commands every 10 ms, a GazeStatus per stereo frame.
//
//   argus-gaze --config deploy/surveillance/gaze.pbtxt

#include <iostream>

#include "common/app/service_cli.hpp"
#include "common/app/shutdown.hpp"
#include "common/core/log.hpp"
#include "services/binocular_tracker/config.hpp"
#include "services/binocular_tracker/node.hpp"

int main(int argc, char** argv) {
  const std::string binary = "argus-gaze";
  argus::log::set_service_name(binary);
  argus::app::ServiceCli cli(binary, "Binocular tracker (seed 001 §2.2-2.4): saccade to the surveillance intruder, "
                                     "fixation, smooth pursuit, vergence, depth and lens control of the stereo head.");
  cli.add_config_option("--tracks", "tracks_topic", "TrackList topic of the surveillance tracker (empty: no cues)");
  if (const auto code = cli.parse(argc, argv)) return *code;
  return argus::app::run_main(binary, [&] {
    argus::config::BinocularTrackerConfig cfg;
    argus::config::LoadedConfig loaded;
    if (cli.load(&cfg, &loaded)) return 0;
    argus::gaze::check_config(cfg, loaded);
    argus::log::set_service_name(cfg.name());
    const uint32_t domain = argus::dds::resolve_domain(cli.domain_flag(), cfg.dds().domain_id());
    argus::app::ShutdownSignal shutdown;  // before any DDS thread exists
    argus::gaze::GazeSummary summary;
    {
      argus::gaze::GazeNode node(cfg, domain, shutdown);
      summary = node.run();
    }  // participant deleted here: its /dev/shm files go with it
    std::cout << argus::gaze::format_summary(summary) << std::flush;
    return 0;
  });
}
