#include "services/surveillance_tracker/eval/eval_sets.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>

#include "common/core/error.hpp"

namespace argus::surveillance::eval {

namespace {

cv::Mat read_image(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty()) throw usage_error("cannot read " + path + " (install the Debian package opencv-doc)");
  return m;
}

}  // namespace

cv::Mat median_background(const std::string& video_path, int samples) {
  cv::VideoCapture cap(video_path);
  if (!cap.isOpened()) throw usage_error("cannot open " + video_path + " (install the Debian package opencv-doc)");
  // Every k-th frame, k from the frame count: only the picked frames are kept in memory.
  const auto count = static_cast<long>(cap.get(cv::CAP_PROP_FRAME_COUNT));
  const long step = std::max(1L, count / std::max(1, samples));
  std::vector<cv::Mat> picked;
  cv::Mat f;
  for (long i = 0; cap.read(f) && static_cast<int>(picked.size()) < std::max(1, samples); ++i) {
    if (i % step == 0) picked.push_back(f.clone());
  }
  if (picked.empty()) throw usage_error(video_path + " has no frames");
  cv::Mat out(picked[0].size(), CV_8UC3);
  std::vector<uint8_t> v(picked.size());
  for (int y = 0; y < out.rows; ++y) {
    for (int x = 0; x < out.cols; ++x) {
      for (int c = 0; c < 3; ++c) {
        for (std::size_t k = 0; k < picked.size(); ++k) v[k] = picked[k].at<cv::Vec3b>(y, x)[c];
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        out.at<cv::Vec3b>(y, x)[c] = v[v.size() / 2];
      }
    }
  }
  return out;
}

std::vector<EvalSet> standard_sets(const std::string& dir) {
  const cv::Mat walkway = median_background(dir + "/vtest.avi");
  std::vector<EvalSet> sets;
  const auto add = [&](std::string name, bool held_out, cv::Mat background, std::vector<uint64_t> seeds,
                       const auto& adjust) {
    EvalSet s;
    s.name = std::move(name);
    s.held_out = held_out;
    s.recipe.name = s.name;
    s.recipe.background_bgr = std::move(background);
    s.recipe.disturbances = {.noise_sigma = 2.0, .flicker = 0.02, .brightness_step = 0.0, .jpeg_quality = 0,
                             .shadow_strength = 0.0};
    adjust(s.recipe);
    s.seeds = std::move(seeds);
    sets.push_back(std::move(s));
  };
  // Tuned on: the walkway of vtest.avi (the deployment's own scene, people removed by the median) and building.jpg.
  add("walkway", false, walkway, {1, 2, 3, 4}, [](SceneRecipe& r) { r.disturbances.shadow_strength = 0.25; });
  add("building", false, read_image(dir + "/building.jpg"), {1, 2, 3, 4}, [](SceneRecipe& r) {
    r.disturbances.noise_sigma = 3.0;
    r.disturbances.jpeg_quality = 80;
  });
  // Held out: other seeds on the walkway (the tuned background, new people, paths and
  // cameras), and three backgrounds never used while tuning.
  add("walkway-unseen", true, walkway, {101, 102, 103, 104}, [](SceneRecipe& r) { r.disturbances.shadow_strength = 0.25; });
  add("leuven", true, read_image(dir + "/leuvenA.jpg"), {201, 202, 203, 204}, [](SceneRecipe& r) {
    r.disturbances.noise_sigma = 3.0;
    r.disturbances.shadow_strength = 0.3;
    r.disturbances.flicker = 0.03;
    r.min_speed_mps = 0.8;
    r.max_speed_mps = 2.0;
  });
  add("home", true, read_image(dir + "/home.jpg"), {301, 302, 303, 304}, [](SceneRecipe& r) {
    r.disturbances.noise_sigma = 4.0;
    r.disturbances.jpeg_quality = 70;
    r.extra_walkers = 3;
  });
  add("aero", true, read_image(dir + "/aero3.jpg"), {401, 402, 403, 404}, [](SceneRecipe& r) {
    r.disturbances.flicker = 0.06;
    r.disturbances.brightness_step = 0.15;
    r.disturbances.jpeg_quality = 60;
    r.extra_walkers = 4;
  });
  return sets;
}

}  // namespace argus::surveillance::eval
