// Binocular tracker (issue 9): milliseconds per stereo frame of GazeTracker::step (fovea
// processing and control) and the real-time factor of the whole surveillance scenario, each
// beside a baseline measured in the same run.
//
//   1. In process: the closed-loop walker scenario of gaze_closed_loop_test (plaza, one walker
//      cued at 0.3 s, 8.3 m → 4.2 m, 6 s at 25 Hz) is run once by run_gaze_closed_loop, which
//      hands every stereo frame to an observer; the frames are kept. They are then replayed,
//      with the same cues, into a fresh GazeTracker `--repeats` times, timing each step, and
//      beside each step the baseline: rendering the same stereo pair (the two
//      world::Renderer::render calls at 320x240 of the loop) from the frame's head state.
//      Replaying rather than timing inside the loop keeps the library's loop as it is, and the
//      tracker is pure (no clock, no threads): the same frames and cues give the same work,
//      which the bench checks (same state sequence as the loop).
//      Per frame: thread CPU time (other processes of the shared machine do not count), the
//      least of the passes (the figure least disturbed by them); then min / median / p95 over
//      the frames, split by the state the frame was processed in: in (µ)Saccade the tracker
//      does no vision, in Fixation / Pursuit / Vergence it runs the NCC and the flow on the
//      foveae (seed 001 §2.2-2.4). One OpenCV thread.
//   2. The scenario (--scenario, on by default when the argus binaries are in the build's bin/):
//      argus launch deploy/surveillance/launch.pbtxt (recorder, gaze, surveillance, two cameras,
//      dynamics as six processes in lockstep) on a random domain in [100, 200], simulated time
//      from `argus report gaze` (stereo frames × 40 ms; dynamics.pbtxt says 9 s). Real-time
//      factor = simulated / wall time, from the launch (the figure), from "all processes ready"
//      and of the lockstep loop alone as argus-dynamics counts it (start-up, discovery and the
//      stop of six processes are the differences). Baseline: run_gaze_closed_loop over
//      the same world (deploy/surveillance/world.pbtxt) for the same 9 s in one process — the
//      gaze loop only (no plaza camera, no surveillance tracker, no recorder, no DDS).
//
//   build/bench/gaze_bench [--repeats 5] [--no-scenario] [--domain N]

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <optional>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "common/config/loader.hpp"
#include "common/core/time.hpp"
#include "common/world/renderer.hpp"
#include "common/world/world.hpp"
#include "services/binocular_tracker/core/saccade.hpp"
#include "services/binocular_tracker/offline/gaze_closed_loop.hpp"
#include "tests/support/process.hpp"
#include "tests/support/scenario.hpp"
#include "world.pb.h"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace gz = argus::gaze;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// CPU time of this thread [ms]: the tracker and the renderer run on it (one OpenCV thread).
double thread_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double cpu_of_children_s() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

struct Stats {
  std::size_t n = 0;
  double min = 0.0, median = 0.0, p95 = 0.0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.median = v[v.size() / 2];
  // Nearest rank: the smallest value with at least 95 % of the frames at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size())));
  s.p95 = v[std::max<std::size_t>(rank, 1) - 1];
  return s;
}

/// The walker of gaze_closed_loop_test.cpp (walker_scenario): enters 8.3 m ahead of the head,
/// 25° to its left, walks towards it and across its view to 4.2 m.
gz::GazeLoopParams walker_scenario() {
  gz::GazeLoopParams p;
  p.world = gz::plaza_world(gz::rounded_path({{-3.5, -4.5}, {2.0, -7.0}, {3.0, -9.0}}));
  p.initial_pan_rad = 0.2;
  p.duration_s = 6.0;
  return p;
}

/// The cue run_gaze_closed_loop gives at t (the walker's true ground position and velocity
/// while it is inside the critical area, from cue_start_s on): the replay must give the
/// tracker exactly what the loop gave it.
std::optional<gz::IntruderCue> loop_cue(const argus::world::World& w, const gz::GazeLoopParams& p,
                                        int64_t t_ns) {
  const double t = argus::time::ns_to_s(t_ns);
  if (t < p.cue_start_s) return std::nullopt;
  std::vector<argus::world::MoverState> movers;
  (void)w.people_at(t, movers);
  for (const auto& m : movers) {
    if (m.id != p.target_id) continue;
    const Eigen::Vector2d ground = m.position_m.head<2>();
    if ((ground.array() < p.critical_min_m.array()).any() || (ground.array() > p.critical_max_m.array()).any()) {
      return std::nullopt;
    }
    return gz::IntruderCue{p.target_id, t_ns, ground, m.velocity_mps.head<2>(), {}};
  }
  return std::nullopt;
}

/// The camera of both eyes as the loop (and argus-camera's synthetic:stereo_head) makes it.
argus::world::PinholeCamera eye_camera(const gz::GazeLoopParams& p, const argus::dynamics::HeadState& head) {
  return argus::camera::eye_camera(p.eyes, head.lens.zoom_mm);
}

// The three groups of frames, by the state the tracker was in when the frame came.
enum Group { kWaitingGroup, kSaccadeGroup, kVisionGroup, kGroups };
Group group_of(gz::GazeState s) {
  switch (s) {
    case gz::GazeState::kWaiting: return kWaitingGroup;
    case gz::GazeState::kSaccade:
    case gz::GazeState::kMicroSaccade: return kSaccadeGroup;
    default: return kVisionGroup;
  }
}

struct Recorded {
  gz::StereoFrame frame;  // images cloned: the observer's references end with its call
  gz::GazeState state_before = gz::GazeState::kWaiting;
  gz::GazeState state_after = gz::GazeState::kWaiting;
};

// Part 1. Returns false when the replay did not reproduce the loop (the figures still print).
bool tracker_per_frame(int repeats) {
  const gz::GazeLoopParams p = walker_scenario();
  std::vector<Recorded> rec;
  gz::GazeState last = gz::GazeState::kWaiting;  // the loop's tracker starts in Waiting
  const gz::GazeLoopResult loop =
      gz::run_gaze_closed_loop(p, [&](const gz::StereoFrame& f, const gz::GazeOutput& out, const gz::GazeLoopFrame&) {
        Recorded r;
        r.frame = f;
        r.frame.left = f.left.clone();
        r.frame.right = f.right.clone();
        r.state_before = last;
        r.state_after = last = out.status.state;
        rec.push_back(std::move(r));
      });

  // What the loop builds (gaze_closed_loop.cpp): the same world, renderer and tracker setup.
  const argus::world::World w(p.world);
  argus::world::Renderer renderer(w, argus::world::render_params(p.world));
  gz::GazeTrackerSetup setup = p.tracker;
  setup.geometry = p.geometry;
  setup.head = p.head;
  setup.tracker.frame_period_ns = argus::time::s_to_ns(1.0 / p.frame_rate_hz);

  const std::size_t n = rec.size();
  std::vector<double> step_ms(n, 1e300), render_ms(n, 1e300);
  bool same = true;
  cv::Mat bgr[2];
  for (int pass = 0; pass < repeats; ++pass) {
    gz::GazeTracker tracker(setup);
    for (std::size_t k = 0; k < n; ++k) {
      const gz::StereoFrame& f = rec[k].frame;
      // Baseline: the loop's two render calls for this head state.
      const argus::kinematics::EyePoses poses = argus::kinematics::eye_poses(p.geometry, gz::head_angles(f.head));
      const argus::world::PinholeCamera cam = eye_camera(p, f.head);
      const double t = argus::time::ns_to_s(f.stamp_ns);
      const double r0 = thread_ms();
      (void)renderer.render(poses.T_world_left_camera, cam, t, bgr[0]);
      (void)renderer.render(poses.T_world_right_camera, cam, t, bgr[1]);
      render_ms[k] = std::min(render_ms[k], thread_ms() - r0);

      // The figure: cue (as the loop gave it) and step. The cue is a copy into the tracker,
      // part of what the node does per frame too.
      const auto cue = loop_cue(w, p, f.stamp_ns);
      const double s0 = thread_ms();
      if (cue) tracker.cue(*cue);
      const gz::GazeOutput out = tracker.step(f);
      step_ms[k] = std::min(step_ms[k], thread_ms() - s0);
      same = same && out.status.state == rec[k].state_after;
    }
  }

  std::array<std::vector<double>, kGroups> by_group;
  for (std::size_t k = 0; k < n; ++k) by_group[group_of(rec[k].state_before)].push_back(step_ms[k]);
  const Stats all = stats(step_ms), render = stats(render_ms), vision = stats(by_group[kVisionGroup]);

  std::printf("gaze loop, walker scenario: %zu stereo frames %dx%d at %.0f Hz (%.1f s); cued at %.2f s, "
              "fixated at %.2f s\n",
              n, p.eyes.width_px, p.eyes.height_px, p.frame_rate_hz, p.duration_s, loop.first_cue_s, loop.fixated_s);
  std::printf("replayed %d times into a fresh GazeTracker, same states as the loop: %s\n", repeats,
              same ? "yes" : "NO (the figures are not of the loop's work)");
  std::printf("per frame: thread CPU time, the least of the %d passes; one OpenCV thread\n\n", repeats);
  std::printf("%-44s %7s %9s %11s %9s\n", "", "frames", "min [ms]", "median [ms]", "p95 [ms]");
  const auto row = [](const char* name, const Stats& s) {
    std::printf("%-44s %7zu %9.3f %11.3f %9.3f\n", name, s.n, s.min, s.median, s.p95);
  };
  row("render both eyes, 2 x 320x240 (baseline)", render);
  row("GazeTracker::step, all frames", all);
  row("  in Waiting (cue check, aperture)", stats(by_group[kWaitingGroup]));
  row("  in Saccade / uSaccade (no vision)", stats(by_group[kSaccadeGroup]));
  row("  in Fixation / Pursuit / Vergence (foveae)", vision);

  constexpr double kBudgetMs = 40.0;  // 25 Hz stereo frames (seed 001 §3)
  std::printf("\ntracker / render (medians): %.2fx all frames, %.2fx fovea frames\n", all.median / render.median,
              vision.median / render.median);
  std::printf("25 Hz frame budget (%.0f ms): tracker %.1f %% median, %.1f %% p95 (fovea frames %.1f %% / %.1f %%); "
              "with the render %.1f %% median\n",
              kBudgetMs, 100.0 * all.median / kBudgetMs, 100.0 * all.p95 / kBudgetMs, 100.0 * vision.median / kBudgetMs,
              100.0 * vision.p95 / kBudgetMs, 100.0 * (all.median + render.median) / kBudgetMs);
  return same;
}

const std::vector<std::string> kScenarioBinaries = {"argus",        "argus-record", "argus-gaze", "argus-surveillance",
                                                    "argus-camera", "argus-dynamics"};

bool scenario_binaries_exist() {
  return std::all_of(kScenarioBinaries.begin(), kScenarioBinaries.end(),
                     [](const std::string& b) { return std::filesystem::exists(argus::test::binary_path(b)); });
}

// Part 2. Exit code of the bench.
int scenario_rtf(unsigned domain) {
  const std::string src = ARGUS_SOURCE_DIR;
  const std::string manifest = src + "/deploy/surveillance/launch.pbtxt";
  const std::string world_file = src + "/deploy/surveillance/world.pbtxt";
  // Removed when the bench exits (tests/support/scenario.cpp), recording and logs included.
  const std::string runs = argus::test::temp_dir("gaze_bench");
  std::printf("\nsurveillance scenario over DDS (argus launch deploy/surveillance/launch.pbtxt, domain %u) ...\n", domain);
  std::fflush(stdout);

  const double cpu0 = cpu_of_children_s();
  const auto t0 = Clock::now();
  argus::test::Process launch(argus::test::binary_path("argus"),
                              {"launch", manifest, "--domain", std::to_string(domain), "--run-root", runs});
  // The launcher says when every process is ready; from then on argus-dynamics steps the
  // lockstep clock. Polled, so the split is good to ~50 ms.
  std::optional<Clock::time_point> ready;
  const auto deadline = t0 + 300s;
  while (launch.running() && Clock::now() < deadline) {
    if (!ready && launch.out().find(" processes ready") != std::string::npos) ready = Clock::now();
    std::this_thread::sleep_for(50ms);
  }
  const auto code = launch.wait(30s);
  const auto t1 = Clock::now();
  const double cpu_dds = cpu_of_children_s() - cpu0;
  if (code != 0) {
    std::fprintf(stderr, "gaze_bench: the scenario failed (exit %d)\n%s%s\n", code.value_or(-1), launch.out().c_str(),
                 launch.err().c_str());
    return 1;
  }
  const std::string recording = argus::test::find_file(runs, "surveillance.mcap");
  argus::test::Process report(argus::test::binary_path("argus"), {"report", "gaze", recording, "--world", world_file});
  (void)report.wait(120s);
  const std::string text = report.out();
  // The gaze controller publishes one status per stereo frame (gaze.pbtxt: every 40 ms).
  const double frames = argus::test::report_value(text, "frames");
  const double sim_dds = frames * 0.04;
  for (const char* key : {"result:", "frames:", "fixation_delay_s:", "max_on_target_error_px:", "max_depth_error:"}) {
    const auto at = text.find(key);
    if (at != std::string::npos) std::printf("  %s\n", text.substr(at, text.find('\n', at) - at).c_str());
  }
  if (!(frames > 0)) {
    std::fprintf(stderr, "gaze_bench: no frames in the report of %s\n%s%s\n", recording.c_str(), report.out().c_str(),
                 report.err().c_str());
    return 1;
  }

  // Baseline: the gaze loop in one process over the scenario's world, head and duration.
  std::printf("the gaze loop in one process (run_gaze_closed_loop, deploy/surveillance/world.pbtxt) ...\n");
  std::fflush(stdout);
  gz::GazeLoopParams p;
  argus::config::LoadedConfig loaded;
  argus::config::load(world_file, {}, &p.world, &loaded);
  p.initial_pan_rad = 0.0;  // dynamics.pbtxt: initial_pan_deg 0
  p.duration_s = sim_dds;
  const auto t2 = Clock::now();
  const gz::GazeLoopResult r = gz::run_gaze_closed_loop(p);
  const double wall_inproc = seconds(Clock::now() - t2);
  const double sim_inproc = static_cast<double>(r.frames.size()) / p.frame_rate_hz;

  const double wall_dds = seconds(t1 - t0);
  const double rtf_dds = sim_dds / wall_dds, rtf_inproc = sim_inproc / wall_inproc;
  // argus-dynamics counts the lockstep loop itself ("9.00 s simulated in 3.42 s"): the wall
  // time without start-up, discovery and the stop of six processes, which weigh a lot in a
  // 9 s scenario.
  std::smatch m;
  const std::string launch_out = launch.out();
  const bool have_loop = std::regex_search(launch_out, m, std::regex("([0-9.]+) s simulated in ([0-9.]+) s"));
  const double sim_loop = have_loop ? std::stod(m[1]) : 0.0, wall_loop = have_loop ? std::stod(m[2]) : 0.0;
  std::printf("\n%-52s %8s %9s %10s %8s\n", "", "sim [s]", "wall [s]", "real time", "CPU [s]");
  std::printf("%-52s %8.2f %9.2f %9.2fx %8.1f\n", "lockstep over DDS, 6 processes, whole launch", sim_dds,
              wall_dds, rtf_dds, cpu_dds);
  if (ready) {
    const double wall_ready = seconds(t1 - *ready);
    std::printf("%-52s %8.2f %9.2f %9.2fx %8s\n", "  from 'all processes ready' to the end (stop incl.)", sim_dds,
                wall_ready, sim_dds / wall_ready, "-");
  }
  if (have_loop && wall_loop > 0) {
    std::printf("%-52s %8.2f %9.2f %9.2fx %8s\n", "  the lockstep loop alone (argus-dynamics' count)", sim_loop,
                wall_loop, sim_loop / wall_loop, "-");
  }
  std::printf("%-52s %8.2f %9.2f %9.2fx %8s\n", "gaze loop in one process, no DDS (baseline)", sim_inproc,
              wall_inproc, rtf_inproc, "-");
  std::printf("over DDS at %.2f of the in-process gaze loop's speed (whole launch)", rtf_dds / rtf_inproc);
  if (have_loop && wall_loop > 0) std::printf(", %.2f (lockstep loop alone)", sim_loop / wall_loop / rtf_inproc);
  std::printf("; whole launch %s real time\n", rtf_dds >= 1.0 ? "faster than" : "SLOWER than");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"GazeTracker ms per stereo frame beside rendering the pair; the surveillance scenario's real-time "
               "factor beside the gaze loop in one process"};
  int repeats = 5;
  bool scenario = scenario_binaries_exist();
  unsigned domain = 0;
  app.add_option("--repeats", repeats, "Replays of the recorded frames (per frame the least counts)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_flag("--scenario,!--no-scenario", scenario,
               "Also run deploy/surveillance over DDS (default: on when the argus binaries are built)");
  app.add_option("--domain", domain, "DDS domain of the scenario (0: random in [100, 200])")->check(CLI::Range(0, 232));
  CLI11_PARSE(app, argc, argv);
  // One thread: the per-frame CPU time is then all of the frame's work, and the figure does
  // not depend on what else the two cores are doing.
  cv::setNumThreads(1);

  const bool same = tracker_per_frame(repeats);
  if (!scenario) {
    std::printf("\n(scenario part skipped: --no-scenario, or the argus binaries are not in %s)\n", ARGUS_BIN_DIR);
    return same ? 0 : 1;
  }
  if (!scenario_binaries_exist()) {
    std::fprintf(stderr, "gaze_bench: --scenario needs %s/{argus,argus-gaze,...}: build them first\n", ARGUS_BIN_DIR);
    return 2;
  }
  if (domain == 0) domain = 100 + std::random_device{}() % 101;
  const int code = scenario_rtf(domain);
  return code != 0 ? code : (same ? 0 : 1);
}
