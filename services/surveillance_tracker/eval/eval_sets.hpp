#pragma once
// The evaluation sets of the surveillance tracker (issue 23): recipes of synthetic_video.hpp
// on real backgrounds from the Debian package opencv-doc, split into the sets the tracker's
// defaults were TUNED on and the HELD-OUT sets that are scored only to report (never to
// choose a parameter). What differs between them: the clip seeds (people, paths, cameras),
// the background photograph (three held-out sets use photographs never seen while tuning;
// walkway-unseen keeps the tuned one), and the disturbances (harder flicker, light steps,
// stronger compression, faster walkers, more people).

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "services/surveillance_tracker/eval/synthetic_video.hpp"

namespace argus::surveillance::eval {

struct EvalSet {
  std::string name;
  bool held_out = false;
  SceneRecipe recipe;
  std::vector<uint64_t> seeds;
};

/// The per-pixel median of `samples` frames spread over a video: the static scene without
/// the people who walk through it. Throws argus::Error (usage) if the video cannot be read.
[[nodiscard]] cv::Mat median_background(const std::string& video_path, int samples = 31);

/// The standard sets, their backgrounds read from `opencv_data_dir` (vtest.avi, building.jpg,
/// leuvenA.jpg, home.jpg, aero3.jpg). Throws argus::Error (usage) naming a missing file.
[[nodiscard]] std::vector<EvalSet> standard_sets(const std::string& opencv_data_dir);

}  // namespace argus::surveillance::eval
