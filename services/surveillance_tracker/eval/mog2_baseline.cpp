#include "services/surveillance_tracker/eval/mog2_baseline.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <tuple>

namespace argus::surveillance::eval {

namespace {
constexpr double kMinIou = 0.3;      // a detection continues a track
constexpr double kMinBoxArea = 100;  // [px] smaller contours are noise
constexpr int kConfirmHits = 3;
constexpr int kMaxMisses = 5;
}  // namespace

Mog2IouTracker::Mog2IouTracker()
    : mog2_(cv::createBackgroundSubtractorMOG2()),
      open_(cv::getStructuringElement(cv::MORPH_RECT, {3, 3})),
      close_(cv::getStructuringElement(cv::MORPH_RECT, {5, 5})) {}

void Mog2IouTracker::step(const cv::Mat& frame, std::vector<MotBox>& confirmed) {
  confirmed.clear();
  mog2_->apply(frame, mask_);
  cv::threshold(mask_, mask_, 200, 255, cv::THRESH_BINARY);  // 127 = shadow: not an object
  cv::morphologyEx(mask_, mask_, cv::MORPH_OPEN, open_);
  cv::morphologyEx(mask_, mask_, cv::MORPH_CLOSE, close_);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask_, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<cv::Rect2d> dets;
  for (const auto& c : contours) {
    const cv::Rect r = cv::boundingRect(c);
    if (r.area() >= kMinBoxArea) dets.emplace_back(r);
  }
  // Greedy: the pair of highest IoU first.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    for (std::size_t j = 0; j < dets.size(); ++j) {
      const double v = iou(tracks_[i].box, dets[j]);
      if (v >= kMinIou) pairs.emplace_back(v, i, j);
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return std::get<0>(a) > std::get<0>(b); });
  std::vector<char> track_done(tracks_.size(), 0), det_done(dets.size(), 0);
  for (const auto& [v, i, j] : pairs) {
    if (track_done[i] || det_done[j]) continue;
    track_done[i] = det_done[j] = 1;
    tracks_[i].box = dets[j];
    ++tracks_[i].hits;
    tracks_[i].misses = 0;
  }
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (!track_done[i]) ++tracks_[i].misses;
  }
  std::erase_if(tracks_, [](const Track& t) { return t.misses > kMaxMisses; });
  for (std::size_t j = 0; j < dets.size(); ++j) {
    if (!det_done[j]) tracks_.push_back({next_id_++, dets[j]});
  }
  for (const Track& t : tracks_) {
    if (t.hits >= kConfirmHits && t.misses == 0) confirmed.push_back({t.id, t.box});
  }
}

}  // namespace argus::surveillance::eval
