#pragma once
// The subcommands of `argus`. Each registers its options on a CLI11 subcommand and returns the
// function that runs it (its exit code).

#include <CLI/CLI.hpp>

#include <functional>

namespace argus::cli {

using Command = std::function<int()>;

/// argus launch MANIFEST [--domain N] [--record FILE] [--run-root DIR] [--set F=V]
Command add_launch(CLI::App& app);

/// argus topic list | echo | hz | pub | info | delay | bw
Command add_topic(CLI::App& app);

/// argus monitor: one refreshed screen of every topic and service
Command add_monitor(CLI::App& app);

/// argus bag info FILE | diff A B | recover FILE -o OUT
Command add_bag(CLI::App& app);

/// argus flow FRAME_A FRAME_B --method hs|hs-pyramid|lk|single-motion --out F.flo
Command add_flow(CLI::App& app);

/// argus kinematics tolerance --head HEAD.pbtxt --plans PLANS.pbtxt [--csv] [--plot F.png]
Command add_kinematics(CLI::App& app);

/// argus report mission RECORDING [-o PICTURE.png] [--world WORLD.pbtxt]
/// argus report tracks RECORDING [-o SHEET.png|VIDEO.avi] [--config SURVEILLANCE.pbtxt]
Command add_report(CLI::App& app);
/// The `tracks` subcommand of `argus report` (report_tracks_command.cpp); its Command runs it.
Command add_report_tracks(CLI::App& report);
/// argus report gaze RECORDING [-o PICTURE.png] [--world WORLD.pbtxt] (report_gaze_command.cpp).
Command add_report_gaze(CLI::App& report);

/// argus calibrate lens [--camera CAMERA.pbtxt] [-o ROWS.pbtxt] (calibrate_command.cpp).
Command add_calibrate(CLI::App& app);

/// argus experiment gaze [--trials N] [--first-seed S | --seeds A,B] [-o DIR] (experiment_command.cpp).
Command add_experiment(CLI::App& app);

}  // namespace argus::cli
