// The real video of opencv-doc (768x576 pedestrians, vtest.avi) through the core: tracks are
// produced, ids persist across frames, nothing crashes over the whole file, and a second run
// on the same frames gives the same tracks. Skipped when opencv-doc is not installed.
#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "services/surveillance_tracker/core/surveillance.hpp"

namespace argus::surveillance {
namespace {

const std::string kVideo = std::string(OPENCV_DATA_DIR) + "/vtest.avi";

struct VideoRun {
  int frames = 0;
  std::map<uint64_t, int> confirmed_frames;  // id -> frames seen confirmed
  std::map<uint64_t, int> first, last;       // id -> first and last confirmed frame
  int max_confirmed = 0;
  uint64_t checksum = 0;                      // of every track of every frame
};

VideoRun run_video(double fps) {
  cv::VideoCapture cap(kVideo);
  VideoRun run;
  SurveillanceTracker tracker{SurveillanceParams{}};
  cv::Mat frame;
  const auto period_ns = static_cast<int64_t>(1e9 / fps);
  while (cap.read(frame)) {
    const FrameResult& r = tracker.step(frame, run.frames * period_ns);
    int confirmed = 0;
    for (const auto& t : r.tracks) {
      run.checksum = run.checksum * 1000003u + t.id * 31u + static_cast<uint64_t>(t.centroid_px.x() * 16.0);
      if (t.state != TrackState::kConfirmed) continue;
      ++confirmed;
      ++run.confirmed_frames[t.id];
      if (!run.first.count(t.id)) run.first[t.id] = run.frames;
      run.last[t.id] = run.frames;
    }
    run.max_confirmed = std::max(run.max_confirmed, confirmed);
    ++run.frames;
  }
  return run;
}

TEST(VtestVideo, TracksPersistOverTheWholeFile) {
  if (!std::filesystem::exists(kVideo)) GTEST_SKIP() << kVideo << " not found (install opencv-doc)";
  double fps = cv::VideoCapture(kVideo).get(cv::CAP_PROP_FPS);
  if (!(fps > 0)) fps = 10.0;
  const VideoRun run = run_video(fps);
  int long_lived = 0, confirmed_track_frames = 0, longest = 0;
  for (const auto& [id, n] : run.confirmed_frames) {
    confirmed_track_frames += n;
    longest = std::max(longest, run.last.at(id) - run.first.at(id) + 1);
    if (n >= 30) ++long_lived;
  }
  const auto ids = static_cast<int>(run.confirmed_frames.size());
  std::printf("vtest: %d frames at %.1f fps, %d confirmed ids, %d ids confirmed >= 30 frames, longest %d frames, "
              "mean %.1f confirmed frames per id, at most %d confirmed at once\n",
              run.frames, fps, ids, long_lived, longest,
              ids > 0 ? static_cast<double>(confirmed_track_frames) / ids : 0.0, run.max_confirmed);
  EXPECT_GT(run.frames, 700);
  EXPECT_GE(run.max_confirmed, 3);      // several people at once
  EXPECT_GE(long_lived, 5);             // walkers keep their id for >= 3 s
  EXPECT_GE(longest, 100);
  EXPECT_GT(confirmed_track_frames, 10 * ids);  // ids persist: not a new id every few frames

  const VideoRun again = run_video(fps);
  EXPECT_EQ(again.checksum, run.checksum);  // determinism: same frames, same tracks
}

}  // namespace
}  // namespace argus::surveillance
