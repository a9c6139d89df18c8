// Surveillance tracker (issue 7): milliseconds per 768x576 frame of vtest.avi for the tracker
// core alone (detection, α-β tracks, assignment; frames decoded beforehand, one thread),
// beside OpenCV's own BackgroundSubtractorMOG2 + findContours on the same frames in the same
// run. Target (issue): at least 500 frames/s for the tracker.
//
//   build/bench/surveillance_bench [--data DIR] [--repeats 3] [--max-frames N]

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/background_segm.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "services/surveillance_tracker/core/surveillance.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = OPENCV_DATA_DIR;
  int repeats = 3;
  int max_frames = 0;
  CLI::App app("Surveillance tracker speed (one thread) beside MOG2 + findContours on vtest.avi");
  app.add_option("--data", data, "Folder with vtest.avi (Debian package opencv-doc)")->capture_default_str();
  app.add_option("--repeats", repeats, "Timed passes over all frames per method (the best counts)")
      ->capture_default_str();
  app.add_option("--max-frames", max_frames, "Frames to use, 0 = all")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);

  cv::VideoCapture cap(data + "/vtest.avi");
  if (!cap.isOpened()) {
    std::fprintf(stderr, "cannot open %s/vtest.avi (install opencv-doc or pass --data)\n", data.c_str());
    return 2;
  }
  double fps = cap.get(cv::CAP_PROP_FPS);
  if (!(fps > 0)) fps = 10.0;
  std::vector<cv::Mat> frames;
  cv::Mat f;
  while (cap.read(f) && (max_frames <= 0 || static_cast<int>(frames.size()) < max_frames)) frames.push_back(f.clone());
  if (frames.empty()) return 1;
  const auto n = static_cast<double>(frames.size());
  std::printf("vtest.avi: %zu frames %dx%d, decoded beforehand; one thread\n", frames.size(), frames[0].cols,
              frames[0].rows);

  // Tracker core, default params (downscale 2: works at 384x288).
  double best_tracker_ms = 1e300;
  argus::surveillance::Counters counters;
  std::size_t last_tracks = 0;
  const auto period_ns = static_cast<int64_t>(1e9 / fps);
  for (int r = 0; r < repeats; ++r) {
    argus::surveillance::SurveillanceTracker tracker{argus::surveillance::SurveillanceParams{}};
    const auto t0 = Clock::now();
    for (std::size_t k = 0; k < frames.size(); ++k) {
      last_tracks = tracker.step(frames[k], static_cast<int64_t>(k) * period_ns).tracks.size();
    }
    best_tracker_ms = std::min(best_tracker_ms, ms_since(t0));
    counters = tracker.counters();
  }

  // OpenCV baseline: MOG2 (defaults) + external contours of its mask, full resolution.
  double best_mog2_ms = 1e300;
  std::size_t contours_total = 0;
  for (int r = 0; r < repeats; ++r) {
    auto mog2 = cv::createBackgroundSubtractorMOG2();
    cv::Mat fg;
    std::vector<std::vector<cv::Point>> contours;
    contours_total = 0;
    const auto t0 = Clock::now();
    for (const auto& frame : frames) {
      mog2->apply(frame, fg);
      cv::findContours(fg, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      contours_total += contours.size();
    }
    best_mog2_ms = std::min(best_mog2_ms, ms_since(t0));
  }

  const double tracker_ms = best_tracker_ms / n, mog2_ms = best_mog2_ms / n;
  std::printf("tracker (detect + track, 384x288 working): %.3f ms/frame = %.0f frames/s  "
              "[%llu tracks created, %llu confirmed, %zu live at the end]\n",
              tracker_ms, 1000.0 / tracker_ms, static_cast<unsigned long long>(counters.tracks_created),
              static_cast<unsigned long long>(counters.tracks_confirmed), last_tracks);
  std::printf("OpenCV MOG2 + findContours (768x576):       %.3f ms/frame = %.0f frames/s  [%.1f contours/frame]\n",
              mog2_ms, 1000.0 / mog2_ms, static_cast<double>(contours_total) / n);
  std::printf("ratio MOG2 / tracker: %.1fx; target >= 500 frames/s: %s\n", mog2_ms / tracker_ms,
              1000.0 / tracker_ms >= 500.0 ? "met" : "NOT met");
  return 0;
}
