// argus experiment gaze: the surveillance scenario on worlds made from seeds (issue 30). Each
// trial writes its world, runs the scenario's launch manifest on it (real processes over DDS,
// in lockstep), scores the recording against that world as `argus report gaze` does, and
// adds a row to one table; a sheet puts every run's picture side by side.
// The worlds and the table: services/binocular_tracker/experiment; the runs: common/launch.

#include <google/protobuf/text_format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/app/shutdown.hpp"
#include "common/config/loader.hpp"
#include "common/core/error.hpp"
#include "common/core/format.hpp"
#include "common/launch/launcher.hpp"
#include "common/launch/manifest.hpp"
#include "common/viz/line_plot.hpp"
#include "services/argus/commands.hpp"
#include "services/binocular_tracker/experiment/gaze_trials.hpp"
#include "services/binocular_tracker/report/gaze_recording.hpp"
#include "surveillance_tracker.pb.h"
#include "vehicle_dynamics.pb.h"
#include "world.pb.h"

namespace argus::cli {
namespace {

namespace fs = std::filesystem;
namespace ge = gaze::experiment;
using format::fixed;

struct ExperimentOptions {
  std::string manifest = "deploy/surveillance/launch.pbtxt";
  std::string world;  // default: world.pbtxt beside the manifest
  std::string out = "experiment-gaze";
  uint32_t trials = 20;
  uint64_t first_seed = 1;
  std::vector<uint64_t> seeds;
  std::optional<uint32_t> domain;
  std::vector<std::string> process_args;  // --arg PROCESS=ARGUMENT, to every run
};

// The area, the head and the duration of the deployment the manifest runs (its
// surveillance.pbtxt and dynamics.pbtxt), so that the worlds fit the scenario that runs them.
ge::TrialRanges ranges_of(const fs::path& deploy_dir) {
  ge::TrialRanges r;
  const fs::path surveillance = deploy_dir / "surveillance.pbtxt", dynamics = deploy_dir / "dynamics.pbtxt";
  if (fs::exists(surveillance)) {
    config::SurveillanceTrackerConfig cfg;
    config::LoadedConfig loaded;
    config::load(surveillance.string(), {}, &cfg, &loaded);
    if (cfg.critical_areas_size() > 0 && cfg.critical_areas(0).vertex_size() >= 3) {
      r.area_min_m = Eigen::Vector2d::Constant(1e9);
      r.area_max_m = Eigen::Vector2d::Constant(-1e9);
      for (const auto& v : cfg.critical_areas(0).vertex()) {
        r.area_min_m = r.area_min_m.cwiseMin(Eigen::Vector2d{v.x_m(), v.y_m()});
        r.area_max_m = r.area_max_m.cwiseMax(Eigen::Vector2d{v.x_m(), v.y_m()});
      }
    }
  }
  if (fs::exists(dynamics)) {
    config::VehicleDynamicsConfig cfg;
    config::LoadedConfig loaded;
    config::load(dynamics.string(), {}, &cfg, &loaded);
    r.head_m = {cfg.head().x_m(), cfg.head().y_m()};
    if (cfg.duration_s() > 0) r.duration_s = cfg.duration_s();
  }
  return r;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw runtime_error("cannot write " + path.string());
}

std::string world_file_text(const ge::TrialSpec& t) {
  std::string body;
  google::protobuf::TextFormat::PrintToString(t.world, &body);
  return "# argus experiment gaze, seed " + std::to_string(t.seed) + ": " + ge::describe(t) +
         "\n# Schema: common/config/proto/world.proto. Person 100 is the intruder (target_id).\n" + body;
}

fs::path find_recording(const fs::path& run_dir) {
  for (const auto& e : fs::directory_iterator(run_dir)) {
    if (e.path().extension() == ".mcap") return e.path();
  }
  return {};
}

// One trial: world file, the scenario run, its score. A run that fails is a row that says why.
ge::TrialResult run_trial(const ExperimentOptions& o, const ge::TrialSpec& spec, const fs::path& dir,
                          app::ShutdownSignal& shutdown, cv::Mat& picture) {
  ge::TrialResult r;
  r.spec = spec;
  // The seed's folder holds this trial only: what an earlier experiment left there goes, so
  // that what is there is what the table says.
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  const fs::path world_path = fs::absolute(dir / "world.pbtxt");
  write_text(world_path, world_file_text(spec));

  launch::LaunchOverrides ov;
  ov.domain = o.domain;
  ov.run_root = dir.string();
  ov.process_args = o.process_args;
  for (const char* camera : {"camera_plaza", "camera_head"}) {
    ov.process_args.push_back(std::string(camera) + "=--set");
    ov.process_args.push_back(std::string(camera) + "=world_file=" + world_path.string());
  }
  if (spec.brightness_change_s >= 0) {
    for (const std::string& a : {"stereo_head.brightness_change_s=" + fixed(spec.brightness_change_s, 1),
                                 "stereo_head.brightness_after=" + fixed(spec.brightness_after, 2)}) {
      ov.process_args.push_back("camera_head=--set");
      ov.process_args.push_back("camera_head=" + a);
    }
  }
  launch::LaunchPlan plan = launch::load_plan(o.manifest, ov);
  launch::LauncherOptions lo;
  lo.echo = false;
  launch::Launcher launcher(std::move(plan), lo);
  const int rc = launcher.run(shutdown);
  const fs::path run_dir = launcher.run_dir();
  if (shutdown.requested()) {  // cut short: not a run to score
    r.failure = "stopped by a signal (logs in " + run_dir.string() + ")";
    return r;
  }
  if (rc != 0) {
    r.failure = "the launch exited with " + std::to_string(rc) + " (logs in " + run_dir.string() + ")";
    return r;
  }
  const fs::path recording = find_recording(run_dir);
  if (recording.empty()) {
    r.failure = "no recording in " + run_dir.string();
    return r;
  }
  gaze::report::GazeReadCounts counts;
  const gaze::report::GazeLog log = gaze::report::read_gaze_recording(recording.string(), {}, counts);
  if (counts.statuses == 0) {
    r.failure = recording.string() + " holds no gaze status";
    return r;
  }
  if (!counts.problems.empty()) {
    r.failure = recording.string() + " is damaged: " + counts.problems.front();
    return r;
  }
  const world::World world(spec.world);
  r.summary = gaze::report::summarize(log, &world, spec.world.target_id());
  r.first_intrusion_s = log.first_intrusion_s;
  r.state_share = ge::state_shares(log);
  r.first_saccade_s = ge::first_saccade_duration_s(log);
  r.ran = true;
  picture = gaze::report::draw_report(log, r.summary);
  viz::write_png((dir / "gaze.png").string(), picture);
  write_text(dir / "report.txt", gaze::report::format_summary(r.summary, log));
  return r;
}

int run_experiment(ExperimentOptions o) {
  if (o.world.empty()) o.world = (fs::path(o.manifest).parent_path() / "world.pbtxt").string();
  if (!fs::exists(o.world)) throw usage_error("experiment gaze: no base world " + o.world + " (give --world)");
  config::WorldConfig base;
  config::LoadedConfig loaded;
  config::load(o.world, {}, &base, &loaded);
  const ge::TrialRanges ranges = ranges_of(fs::path(o.manifest).parent_path());
  std::vector<uint64_t> seeds = o.seeds;
  if (seeds.empty()) {
    for (uint32_t i = 0; i < o.trials; ++i) seeds.push_back(o.first_seed + i);
  }
  // A seed once: its folder holds one trial.
  std::vector<uint64_t> unique;
  for (const uint64_t seed : seeds) {
    if (std::find(unique.begin(), unique.end(), seed) == unique.end()) unique.push_back(seed);
  }
  seeds = unique;
  // Every world first: a range that leaves no room fails now, not after an hour of runs.
  std::vector<ge::TrialSpec> specs;
  for (const uint64_t seed : seeds) specs.push_back(ge::make_trial(base, ranges, seed));
  fs::create_directories(o.out);
  std::cout << "argus experiment gaze: " << specs.size() << " trials of " << o.manifest << " on worlds from "
            << o.world << " (area x " << fixed(ranges.area_min_m.x(), 1) << ".." << fixed(ranges.area_max_m.x(), 1)
            << " m, y " << fixed(ranges.area_min_m.y(), 1) << ".." << fixed(ranges.area_max_m.y(), 1) << " m, "
            << fixed(ranges.duration_s, 1) << " s each); results in " << o.out << std::endl;

  app::ShutdownSignal shutdown;
  std::vector<ge::TrialResult> results;
  std::vector<cv::Mat> pictures;
  for (size_t i = 0; i < specs.size() && !shutdown.requested(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    cv::Mat picture;
    ge::TrialResult r;
    try {
      r = run_trial(o, specs[i], fs::path(o.out) / ("seed_" + std::to_string(specs[i].seed)), shutdown, picture);
    } catch (const std::exception& e) {  // this trial failed; the others and the table go on
      r = ge::TrialResult{};
      r.spec = specs[i];
      r.failure = e.what();
      picture = cv::Mat();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "[" << i + 1 << "/" << specs.size() << "] seed " << r.spec.seed << " (" << ge::describe(r.spec) << "): ";
    if (!r.ran) {
      std::cout << "FAILED: " << r.failure;
    } else {
      const auto& s = r.summary;
      const ge::TrialVerdict v = ge::judge(r);
      std::cout << (s.fixation_delay_s >= 0 ? "fixated +" + fixed(s.fixation_delay_s, 2) + " s" : "not fixated")
                << (r.first_saccade_s >= 0 ? " (saccade " + fixed(r.first_saccade_s, 2) + " s)" : "")
                << ", error p95 " << fixed(s.p95_on_target_error_px, 2) << " max " << fixed(s.max_on_target_error_px, 2)
                << " px, off target " << s.off_target_frames << "/" << s.truth_frames << ", losses " << s.losses
                << ", depth p95 " << fixed(100.0 * s.p95_depth_error, 2) << " %, in focus "
                << (s.focus_frames > 0 ? fixed(100.0 * ge::in_focus_share(s), 0) + " %" : std::string("-")) << " -> " << (v.fixated_in_time ? "F" : "-")
                << (v.pursuit_ok ? "P" : "-") << (v.losses_ok ? "L" : "-") << (v.depth_ok ? "D" : "-")
                << (v.focus_ok ? "A" : "-");
    }
    std::cout << " (" << fixed(wall, 1) << " s)" << std::endl;
    results.push_back(std::move(r));
    pictures.push_back(std::move(picture));
    // The table after every trial: a long experiment stopped or crashed keeps what it ran.
    write_text(fs::path(o.out) / "table.md", ge::format_table_markdown(results));
    write_text(fs::path(o.out) / "table.csv", ge::format_table_csv(results));
  }
  const std::string table = ge::format_table_markdown(results);
  const fs::path sheet = fs::path(o.out) / "sheet.png";
  if (!results.empty()) viz::write_png(sheet.string(), ge::draw_sheet(results, pictures));
  std::cout << "\n" << table << "\ntable: " << (fs::path(o.out) / "table.md").string() << " (and table.csv), sheet: "
            << sheet.string() << ", each run in " << (fs::path(o.out) / "seed_<N>").string() << "\n";
  if (shutdown.requested()) {
    std::cout << "stopped after " << results.size() << " of " << specs.size() << " trials (signal)\n";
    return 1;
  }
  const bool all_ran = std::all_of(results.begin(), results.end(), [](const ge::TrialResult& r) { return r.ran; });
  return all_ran ? 0 : 1;
}

}  // namespace

Command add_experiment(CLI::App& app) {
  auto o = std::make_shared<ExperimentOptions>();
  app.require_subcommand(1);
  auto* gaze = app.add_subcommand("gaze", "The surveillance scenario on plaza worlds made from seeds: one table, one sheet");
  gaze->add_option("--trials", o->trials, "Number of trials, seeds first-seed, first-seed + 1, ...")
      ->check(CLI::Range(1, 10000));
  gaze->add_option("--first-seed", o->first_seed, "The first trial's seed");
  gaze->add_option("--seeds", o->seeds, "Exactly these seeds (beats --trials/--first-seed), e.g. --seeds 3 17 42")
      ->delimiter(',');
  gaze->add_option("--launch", o->manifest, "The scenario's launch manifest; its surveillance.pbtxt and dynamics.pbtxt "
                                            "give the critical area, the head and the duration")
      ->check(CLI::ExistingFile);
  gaze->add_option("--world", o->world, "Base world (a PLAZA WorldConfig; default world.pbtxt beside the manifest): "
                                        "its plaza and rendering are kept, its people replaced");
  gaze->add_option("-o,--output", o->out, "Folder for the worlds, the runs, table.md, table.csv and sheet.png");
  gaze->add_option("--arg", o->process_args,
                   "Append an argument to one process of every run: PROCESS=ARGUMENT (repeatable), e.g. "
                   "--arg gaze=--set --arg gaze=fixation.position_gain_per_s=15 to try a change on every world");
  gaze->add_option("--domain", o->domain, "DDS domain of the runs (beats the manifest's)")->check(CLI::Range(0, 232));
  gaze->footer(
      "Each seed draws the intruder's approach (west, east, the far side, across the critical area), speed\n"
      "(0.5-2.0 m/s) and entry time, 0-6 people crossing outside the area, and sometimes a pillar, a second\n"
      "intruder and a change of light. The same seed gives the same world and, in lockstep, the same run.\n"
      "Targets per run (the table's F P L D A): fixated within 0.5 s of the first intrusion; pursuit on the\n"
      "intruder (off target in <= 5 % of the checked frames) with error p95 <= 5 px and max <= 10 px; at\n"
      "most one loss; fixated and depth error p95 <= 3 % at 3-8 m; fixated and the target in the lens' depth of field "
      "in >= 95 % of the pursuit frames from 1 s after the fixation.\n"
      "Exit 0 when every run ran (whatever the results), 1 when one failed or the command was stopped.");
  return [o, gaze]() -> int { return gaze->parsed() ? run_experiment(*o) : -1; };
}

}  // namespace argus::cli
