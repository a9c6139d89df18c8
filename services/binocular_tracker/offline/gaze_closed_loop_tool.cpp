// Tuning tool: runs the default gaze loop (the walker of the closed-loop tests, optionally with
// the pillar) and prints the transitions and the per-frame table. Not installed.
//   gaze_closed_loop_tool [duration_s] [pillar] [defocus]   (words in any order after the duration)
#include <cstdlib>
#include <iostream>
#include <string>

#include "services/binocular_tracker/offline/gaze_closed_loop.hpp"

int main(int argc, char** argv) {
  using namespace argus::gaze;
  GazeLoopParams p;
  p.world = plaza_world({{-3.5, -4.5}, {2.0, -7.0}, {3.0, -9.0}});
  p.initial_pan_rad = 0.2;
  p.duration_s = argc > 1 ? std::atof(argv[1]) : 6.0;
  for (int k = 2; k < argc; ++k) {
    if (std::string(argv[k]) == "pillar") p.extra_boxes.push_back(pillar(-0.3, -8.3));
    if (std::string(argv[k]) == "defocus") p.eyes.defocus = argus::world::DefocusParams{};
  }
  const GazeLoopResult r = run_gaze_closed_loop(p);
  std::cout << format_result(r, true);
  return 0;
}
