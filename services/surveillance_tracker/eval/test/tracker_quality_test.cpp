// argus-surveillance on generated clips of the TUNED sets (eval_sets.hpp), beside the MOG2 +
// IoU baseline in the same run. The held-out sets are scored by
// tests/bench/tracker_quality_bench only.
//
// What this guards, measured when it landed (first clip of each tuned set, the
// deploy/surveillance_vtest config): the clips are trackable (the baseline, untuned, reaches
// MOTA 0.50 and 0.41), and the shipped tracker keeps the recall it has (walkway 0.68,
// building 0.76, the baseline's 0.62 and 0.55) and its determinism. Its MOTA is far below the
// baseline's (walkway -0.66, building -0.03: whole people come out as several part tracks;
// issue 23 is open for that): the floors below are today's, to be raised by the tracker that
// meets the targets.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/config/loader.hpp"
#include "services/surveillance_tracker/config.hpp"
#include "services/surveillance_tracker/core/surveillance.hpp"
#include "services/surveillance_tracker/eval/clip_score.hpp"
#include "services/surveillance_tracker/eval/eval_sets.hpp"
#include "services/surveillance_tracker/eval/mog2_baseline.hpp"

namespace argus::surveillance::eval {
namespace {

SurveillanceParams vtest_params() {
  config::SurveillanceTrackerConfig cfg;
  config::LoadedConfig loaded;
  config::load(ARGUS_SOURCE_DIR "/deploy/surveillance_vtest/surveillance.pbtxt", {}, &cfg, &loaded);
  SurveillanceParams p = params_of(cfg);
  p.ground = {};
  p.zones = {};
  return p;
}

struct Scores {
  MotSummary ours, base;
  uint64_t checksum = 0;  // of argus' boxes, for determinism
};

Scores score(const Scene& scene) {
  SurveillanceTracker ours(vtest_params());
  Mog2IouTracker base;
  auto a = MotAccumulator::for_boxes(kMinIou), b = MotAccumulator::for_boxes(kMinIou);
  std::vector<MotBox> base_boxes;
  cv::Mat grey;
  Scores s;
  for (int k = 0; k < scene.frames; ++k) {
    const Frame f = render(scene, k);
    cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
    const std::vector<MotBox> boxes = confirmed_boxes(ours.step(grey, f.stamp_ns).tracks);
    for (const auto& h : boxes) {
      s.checksum = s.checksum * 1000003u + h.id * 31u + static_cast<uint64_t>(std::llround(h.box_px.x + 1e6));
    }
    score_frame(a, f.truth, boxes);
    base.step(grey, base_boxes);
    score_frame(b, f.truth, base_boxes);
  }
  s.ours = a.summary();
  s.base = b.summary();
  return s;
}

TEST(TrackerQuality, OnTunedClipsTheBaselineTracksAndArgusKeepsItsRecallAndItsDeterminism) {
  const std::string data = OPENCV_DATA_DIR;
  if (!std::filesystem::exists(data + "/vtest.avi")) GTEST_SKIP() << "opencv-doc not installed";
  for (const auto& set : standard_sets(data)) {
    if (set.held_out) continue;
    const Scene scene = make_scene(set.recipe, set.seeds.front());
    const Scores s = score(scene);
    std::printf("%s seed %llu: argus MOTA %.3f IDF1 %.3f recall %.3f idsw %llu | MOG2+IoU MOTA %.3f IDF1 %.3f "
                "recall %.3f idsw %llu\n",
                set.name.c_str(), static_cast<unsigned long long>(set.seeds.front()), s.ours.mota, s.ours.idf1,
                s.ours.recall, static_cast<unsigned long long>(s.ours.id_switches), s.base.mota, s.base.idf1,
                s.base.recall, static_cast<unsigned long long>(s.base.id_switches));
    EXPECT_GE(s.base.mota, 0.35) << set.name;   // trackable by the untuned peer
    EXPECT_GE(s.ours.recall, 0.6) << set.name;  // argus finds the people ...
    EXPECT_GE(s.ours.mota, -0.8) << set.name;   // ... in too many pieces (today's floor)
    EXPECT_EQ(score(scene).checksum, s.checksum) << set.name;
  }
}

}  // namespace
}  // namespace argus::surveillance::eval
