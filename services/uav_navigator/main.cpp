// argus-nav: vision-only navigation of the seed 002 quadrotor to a goal in the synthetic city
// (strategy flow_junction, seed 002) or through the obstacle course (egomotion_sensors,
// seed 000). One command per forward-camera frame.
//
//   argus-nav --config deploy/uav_mission/nav.pbtxt
//   argus-nav --goal-name wide_straight --config deploy/uav_mission/nav.pbtxt
//   argus-nav --set goal.x_m=48 --set goal.y_m=130 --set dds.time_mode=LOCKSTEP

#include <iostream>

#include "common/app/service_cli.hpp"
#include "common/app/shutdown.hpp"
#include "common/core/log.hpp"
#include "services/uav_navigator/node.hpp"

int main(int argc, char** argv) {
  const std::string binary = "argus-nav";
  argus::log::set_service_name(binary);
  argus::app::ServiceCli cli(binary, "Vision-only UAV navigation (seed 002 flow and junctions, seed 000 "
                                     "egomotion and distance sensors): one NavCommand per camera frame.");
  cli.add_config_option("--goal-name", "goal_name", "Fly to this one of the config's named `goals`");
  if (const auto code = cli.parse(argc, argv)) return *code;
  return argus::app::run_main(binary, [&] {
    argus::config::UavNavigatorConfig cfg;
    argus::config::LoadedConfig loaded;
    if (cli.load(&cfg, &loaded)) return 0;
    argus::log::set_service_name(cfg.name());
    const uint32_t domain = argus::dds::resolve_domain(cli.domain_flag(), cfg.dds().domain_id());
    argus::app::ShutdownSignal shutdown;
    argus::nav::NavSummary summary;
    {
      argus::nav::NavNode node(cfg, domain, shutdown);
      summary = node.run();
    }
    std::cout << argus::nav::format_summary(summary) << std::flush;
    return 0;
  });
}
