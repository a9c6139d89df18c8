// argus: the command-line front of the system.
//
//   argus launch deploy/demo/launch.pbtxt     run a scenario (multi-process)
//   argus topic list | echo T | hz T | pub | info | delay | bw   look at a running system
//   argus monitor                             every topic's rate and every service's status, refreshed
//   argus flow A.png B.png --out F.flo        optical flow between two frames
//   argus kinematics tolerance --head H --plans P   tolerance plans of a stereo head
//   argus report mission RUN.mcap -o MAP.png  what a recorded UAV mission did, as a picture
//   argus report gaze RUN.mcap -o GAZE.png    what the binocular head did in a surveillance run
//   argus calibrate lens                      seed 001's lens calibration on the simulated eye
//   argus experiment gaze --trials 20      the surveillance scenario on worlds made from seeds
//   argus --help                              every subcommand

#include <iostream>

#include "common/app/service_cli.hpp"
#include "common/core/log.hpp"
#include "services/argus/commands.hpp"

int main(int argc, char** argv) {
  argus::log::set_service_name("argus");
  argus::log::init_from_env();
  CLI::App app("argus: surveillance and UAV navigation services over DDS", "argus");
  app.set_version_flag("--version", std::string("argus ") + argus::app::version());
  app.require_subcommand(1);
  app.footer("Exit codes: 0 done, 1 runtime failure, 2 bad usage or config.\n"
             "Environment: ARGUS_DOMAIN, ARGUS_DDS_PROFILES, ARGUS_SECURITY_KEYSTORE,\n"
             "ARGUS_SECURITY_IDENTITY (default 'tools'; the launcher uses 'launch'), ARGUS_LOG_LEVEL.");
  std::vector<std::pair<CLI::App*, argus::cli::Command>> commands;
  auto* launch = app.add_subcommand("launch", "Run the processes of a scenario manifest");
  commands.emplace_back(launch, argus::cli::add_launch(*launch));
  auto* topic = app.add_subcommand("topic", "Look at a running system: list, echo, hz, pub, info, delay, bw");
  commands.emplace_back(topic, argus::cli::add_topic(*topic));
  auto* monitor = app.add_subcommand("monitor", "One screen of a running system, refreshed: topics and services");
  commands.emplace_back(monitor, argus::cli::add_monitor(*monitor));
  auto* bag = app.add_subcommand("bag", "Recordings (MCAP): info, diff, record, recover, export, filter, merge");
  commands.emplace_back(bag, argus::cli::add_bag(*bag));
  auto* flow = app.add_subcommand("flow", "Optical flow between two frames: .flo + colour PNG, or LK tracks");
  commands.emplace_back(flow, argus::cli::add_flow(*flow));
  auto* kinematics = app.add_subcommand("kinematics", "Kinematic tolerance analysis of a stereo head (seed 000)");
  commands.emplace_back(kinematics, argus::cli::add_kinematics(*kinematics));
  auto* report = app.add_subcommand("report", "Summaries and pictures of recorded runs: mission, tracks, gaze");
  commands.emplace_back(report, argus::cli::add_report(*report));
  auto* calibrate = app.add_subcommand("calibrate", "Calibrate a simulated sensor as its paper does: lens");
  commands.emplace_back(calibrate, argus::cli::add_calibrate(*calibrate));
  auto* experiment = app.add_subcommand("experiment", "Run a scenario on generated worlds and tabulate: gaze");
  commands.emplace_back(experiment, argus::cli::add_experiment(*experiment));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  for (auto& [sub, run] : commands) {
    if (sub->parsed()) return argus::app::run_main("argus " + sub->get_name(), run);
  }
  return 2;
}
