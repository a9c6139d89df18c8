// Real-time factor of the uav_mission scenario (issue 8: at least 3x real time with the camera
// at 25 Hz and the dynamics at 1 kHz, on this 2-core machine), with the share of each stage.
//
//   1. The full lockstep mission over DDS, exactly as `deploy/run.sh demo` runs it: argus
//      launch deploy/uav_mission/launch.pbtxt (argus-dynamics, argus-camera, argus-nav,
//      argus-record as four processes), then `argus report mission` for the simulated time.
//      Real-time factor = simulated time / wall time; CPU time of all processes.
//   2. The baseline in the same run: the same mission in one process without DDS
//      (services/uav_navigator/offline/closed_loop: the same renderer, navigator and
//      simulator), with the wall time of each stage (render, navigator, dynamics).
//   The ratio of the two is what the multi-process DDS lockstep costs.
//
//   build/bench/mission_bench [--goal-name wide_to_narrow_left] [--domain 70]

#include <CLI/CLI.hpp>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "services/uav_navigator/offline/closed_loop.hpp"
#include "services/uav_navigator/offline/goals.hpp"
#include "tests/support/process.hpp"
#include "tests/support/scenario.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

double cpu_of_children_s() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Real-time factor of the lockstep uav_mission over DDS beside the same mission in one process"};
  std::string goal_name = "wide_to_narrow_left";
  unsigned domain = 70;
  app.add_option("--goal-name", goal_name, "A goal of deploy/uav_mission/nav.pbtxt (and of offline/goals.hpp)");
  app.add_option("--domain", domain, "DDS domain of the lockstep run")->check(CLI::Range(0, 232));
  CLI11_PARSE(app, argc, argv);

  const argus::nav::NamedGoal* goal = nullptr;
  for (const auto& g : argus::nav::kCityGoals) {
    if (g.name == goal_name) goal = &g;
  }
  if (goal == nullptr) {
    std::fprintf(stderr, "mission_bench: no goal '%s' in services/uav_navigator/offline/goals.hpp\n", goal_name.c_str());
    return 2;
  }

  // 1. Lockstep over DDS, four processes.
  const std::string runs = argus::test::temp_dir("mission_bench");
  const std::string manifest = std::string(ARGUS_SOURCE_DIR) + "/deploy/uav_mission/launch.pbtxt";
  std::printf("lockstep mission over DDS (argus launch %s, goal %s) ...\n", "deploy/uav_mission/launch.pbtxt",
              goal_name.c_str());
  std::fflush(stdout);
  const double cpu0 = cpu_of_children_s();
  const auto t0 = Clock::now();
  argus::test::Process launch(argus::test::binary_path("argus"),
                              {"launch", manifest, "--domain", std::to_string(domain), "--run-root", runs, "--arg",
                               "nav=--goal-name=" + goal_name});
  const auto code = launch.wait(600s);
  const double wall_dds = seconds(Clock::now() - t0);
  const double cpu_dds = cpu_of_children_s() - cpu0;
  if (code != 0) {
    std::fprintf(stderr, "mission_bench: the mission failed (exit %d)\n%s%s\n", code.value_or(-1), launch.out().c_str(),
                 launch.err().c_str());
    return 1;
  }
  const std::string recording = argus::test::find_file(runs, "uav_mission.mcap");
  argus::test::Process report(argus::test::binary_path("argus"), {"report", "mission", recording});
  (void)report.wait(120s);
  const double sim_dds = argus::test::report_value(report.out(), "time_s");
  std::printf("%s", report.out().c_str());

  // 2. The same mission in one process, no DDS.
  std::printf("the same mission in one process (offline closed loop) ...\n");
  std::fflush(stdout);
  argus::nav::ClosedLoopParams p;
  p.start_position_m = {goal->start.x_m, goal->start.y_m, 0.0};
  p.start_yaw_rad = goal->start_yaw_rad;
  p.goal = goal->goal;
  p.timeout_s = 300.0;
  const auto t1 = Clock::now();
  const argus::nav::MissionSummary s = argus::nav::run_closed_loop(p);
  const double wall_inproc = seconds(Clock::now() - t1);
  const double stages = s.wall.render_s + s.wall.navigator_s + s.wall.dynamics_s;

  const double rtf_dds = sim_dds / wall_dds;
  const double rtf_inproc = s.time_s / wall_inproc;
  std::printf("\n%-44s %10s %10s %12s %10s\n", "", "sim [s]", "wall [s]", "real time", "CPU [s]");
  std::printf("%-44s %10.1f %10.1f %11.2fx %10.1f\n", "lockstep over DDS, 4 processes (the figure)", sim_dds, wall_dds,
              rtf_dds, cpu_dds);
  std::printf("%-44s %10.1f %10.1f %11.2fx %10s\n", "one process, no DDS (baseline)", s.time_s, wall_inproc, rtf_inproc,
              "-");
  std::printf("target: >= 3x real time; DDS lockstep runs at %.2f of the in-process speed (%s)\n", rtf_dds / rtf_inproc,
              rtf_dds >= 3.0 ? "target met" : "TARGET MISSED");
  std::printf("\nshare of each stage (in process, %d frames at 25 Hz, physics at 1 kHz):\n", s.frames);
  const auto row = [&](const char* name, double t) {
    std::printf("  %-34s %8.2f s  %5.1f %%  %6.2f ms/frame\n", name, t, 100.0 * t / stages,
                1e3 * t / std::max(1, s.frames));
  };
  row("render (camera, 640x480)", s.wall.render_s);
  row("navigator (Horn-Schunck, Tables 2-4)", s.wall.navigator_s);
  row("dynamics (40 RK4 steps per frame)", s.wall.dynamics_s);
  std::printf("  %-34s %8.2f s  (loop overhead %.2f s)\n", "sum", stages, wall_inproc - stages);
  return 0;
}
