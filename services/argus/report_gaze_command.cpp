// argus report gaze RECORDING [-o PICTURE.png] [--world WORLD.pbtxt]: what the binocular head
// did in a recorded surveillance run — when it was cued and fixated, the fixation error during
// pursuit, the depth error against the synthetic world's truth, every state transition with its
// cause — and a picture (services/binocular_tracker/report does the work; this reads the file).

#include <iostream>

#include "common/config/loader.hpp"
#include "common/core/error.hpp"
#include "common/viz/line_plot.hpp"
#include "services/argus/commands.hpp"
#include "services/binocular_tracker/report/gaze_recording.hpp"
#include "services/binocular_tracker/report/gaze_report.hpp"
#include "world.pb.h"

namespace argus::cli {
namespace {

namespace gr = gaze::report;

struct GazeOptions {
  std::string file, out, world;
  gr::GazeTopics topics;
};

int run_gaze(const GazeOptions& o) {
  gr::GazeReadCounts counts;
  const gr::GazeLog log = gr::read_gaze_recording(o.file, o.topics, counts);
  for (const auto& p : counts.problems) std::cerr << "argus report: " << o.file << ": " << p << "\n";
  const uint64_t undecodable = counts.undecodable;
  if (counts.statuses == 0) {
    throw usage_error(o.file + ": no GazeStatus messages on '" + o.topics.status + "'; record the scenario with " +
                      o.topics.status + " (deploy/surveillance/launch.pbtxt does)");
  }
  std::unique_ptr<world::World> world;
  uint32_t intruder = 0;
  if (!o.world.empty()) {
    config::WorldConfig world_cfg;
    config::LoadedConfig loaded;
    config::load(o.world, {}, &world_cfg, &loaded);
    world = std::make_unique<world::World>(world_cfg);
    intruder = world_cfg.target_id();
  }
  const gr::GazeSummary s = gr::summarize(log, world.get(), intruder);
  std::cout << gr::format_summary(s, log);
  size_t without_head = 0;
  for (const auto& f : log.frames) without_head += f.head_known && f.cameras_known ? 0 : 1;
  if (world && without_head > 0) {
    std::cout << "note: " << without_head << " statuses without the head state or camera_info of their stamp (record "
              << o.topics.head << " and " << o.topics.left_info << "): no truth for them\n";
  }
  if (undecodable > 0) std::cout << "note: " << undecodable << " messages could not be decoded (skipped)\n";
  if (!o.out.empty()) {
    viz::write_png(o.out, gr::draw_report(log, s));
    std::cout << "picture: " << o.out << "\n";
  }
  return 0;
}

}  // namespace

std::function<int()> add_report_gaze(CLI::App& report) {
  auto o = std::make_shared<GazeOptions>();
  auto* gaze = report.add_subcommand("gaze", "The binocular head in a recorded surveillance run: fixation, pursuit, depth");
  gaze->add_option("file", o->file, "Recording (.mcap) with gaze/status, head/state, head/left/camera_info")
      ->required()
      ->check(CLI::ExistingFile);
  gaze->add_option("-o,--output", o->out,
                   "Picture (PNG): ground track against the truth, fixation error, depth and state over time");
  gaze->add_option("--world", o->world,
                   "World config (text WorldConfig) the run was rendered from, e.g. deploy/surveillance/world.pbtxt: "
                   "scores the fixation error and the depth against the truth (on its target_id; without one, on "
                   "the person under the first match)");
  gaze->add_option("--status-topic", o->topics.status, "GazeStatus topic in the recording");
  gaze->add_option("--head-topic", o->topics.head, "HeadState topic in the recording");
  gaze->add_option("--camera-info-topic", o->topics.left_info, "The left eye's CameraInfo topic");
  gaze->footer("Prints `result: fixated|not fixated`, fixated_s, fixation_delay_s, the errors in pursuit and the\n"
               "depth error (with --world), then every transition and its cause. Exit 0 when the recording\n"
               "could be read, whatever the result.");
  return [o, gaze]() -> int { return gaze->parsed() ? run_gaze(*o) : -1; };
}

}  // namespace argus::cli
