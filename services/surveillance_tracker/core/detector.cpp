#include "services/surveillance_tracker/core/detector.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "common/core/error.hpp"

namespace argus::surveillance {

namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

// Grey-level threshold as an integer: for an integer difference d, d > t <=> d > floor(t).
int int_threshold(double t) { return static_cast<int>(std::floor(t)); }

}  // namespace

MotionDetector::MotionDetector(const DetectorParams& params) : params_(params) {
  validate(params_);
  if (params_.differencing.open_px > 0) {
    open_kernel_ = cv::getStructuringElement(cv::MORPH_RECT, {params_.differencing.open_px, params_.differencing.open_px});
  }
  if (params_.differencing.close_px > 0) {
    close_kernel_ = cv::getStructuringElement(cv::MORPH_RECT, {params_.differencing.close_px, params_.differencing.close_px});
  }
  history_.resize(idx(params_.frame_difference_lag) + 1);
}

void MotionDetector::reset() {
  head_ = -1;
  frames_seen_ = 0;
  input_size_ = {};
}

void MotionDetector::allocate(cv::Size input_size) {
  input_size_ = input_size;
  const int s = params_.downscale;
  working_size_ = {std::max(1, input_size.width / s), std::max(1, input_size.height / s)};
  for (auto& h : history_) h.create(working_size_, CV_8UC1);
  background_.create(working_size_, CV_8UC1);
  background_ = cv::Scalar(0);
  stable_frames_.create(working_size_, CV_8UC1);
  stable_frames_ = cv::Scalar(0);
  background_known_.create(working_size_, CV_8UC1);
  background_known_ = cv::Scalar(0);
  mask_.create(working_size_, CV_8UC1);
  morph_tmp_.create(working_size_, CV_8UC1);
  head_ = -1;
  frames_seen_ = 0;
}

void MotionDetector::to_working_grey(const cv::Mat& frame) {
  const cv::Mat* grey = &frame;
  if (frame.channels() == 3) {
    cv::cvtColor(frame, grey_full_, cv::COLOR_BGR2GRAY);
    grey = &grey_full_;
  } else if (frame.channels() == 4) {
    cv::cvtColor(frame, grey_full_, cv::COLOR_BGRA2GRAY);
    grey = &grey_full_;
  }
  head_ = (head_ + 1) % static_cast<int>(history_.size());
  cv::Mat& out = history_[idx(head_)];
  // Box average (INTER_AREA): itself a low-pass, so the reduction aliases nothing the seed's
  // low-pass would have kept (seed 001 §2.1: "all the images are low-pass filtered").
  const cv::Mat* src = grey;
  if (params_.downscale > 1) {
    cv::resize(*grey, grey_small_, working_size_, 0, 0, cv::INTER_AREA);
    src = &grey_small_;
  }
  if (params_.differencing.lowpass_sigma_px > 0.0) {
    const double sg = params_.differencing.lowpass_sigma_px;
    cv::GaussianBlur(*src, out, cv::Size(0, 0), sg, sg, cv::BORDER_REPLICATE);
  } else {
    src->copyTo(out);
  }
}

// One pass over the pixels: frame-to-frame difference, the stable-pixel counter that
// maintains the background, background difference, both thresholds, and the choice between
// them (background where it is known, frame-to-frame elsewhere).
void MotionDetector::fuse_masks(const cv::Mat& previous) {
  const cv::Mat& current = history_[idx(head_)];
  const int t_ff = int_threshold(params_.differencing.threshold);
  const int t_bg = int_threshold(params_.background_threshold);
  const int n_stable = params_.background_stable_frames;
  const uint8_t use_ff = params_.frame_differencing ? 0xFF : 0;
  const uint8_t use_bg = params_.background ? 0xFF : 0;
  const int w = working_size_.width;
  for (int y = 0; y < working_size_.height; ++y) {
    const uint8_t* c = current.ptr<uint8_t>(y);
    const uint8_t* p = previous.ptr<uint8_t>(y);
    uint8_t* bg = background_.ptr<uint8_t>(y);
    uint8_t* st = stable_frames_.ptr<uint8_t>(y);
    uint8_t* known = background_known_.ptr<uint8_t>(y);
    uint8_t* out = mask_.ptr<uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const int cx = c[x];
      const uint8_t moving = std::abs(cx - p[x]) > t_ff ? 0xFF : 0;
      const int s = moving ? 0 : std::min(st[x] + 1, 255);
      st[x] = static_cast<uint8_t>(s);
      const bool absorb = s >= n_stable;  // still long enough: it is background
      bg[x] = absorb ? c[x] : bg[x];
      known[x] = absorb ? 0xFF : known[x];
      const uint8_t fg = std::abs(cx - bg[x]) > t_bg ? 0xFF : 0;
      // Where the background is known it decides alone: frame differencing would add the
      // strip the target has just left and pull the foot point back along its path.
      const uint8_t k = known[x] & use_bg;
      out[x] = static_cast<uint8_t>((k & fg) | (~k & moving & use_ff));
    }
  }
}

void MotionDetector::morphology() {
  // Opening removes specks, closing fills holes and joins the parts of one body. Erode and
  // dilate by hand into a reused buffer (morphologyEx would allocate its temporary).
  if (!open_kernel_.empty()) {
    cv::erode(mask_, morph_tmp_, open_kernel_);
    cv::dilate(morph_tmp_, mask_, open_kernel_);
  }
  if (!close_kernel_.empty()) {
    cv::dilate(mask_, morph_tmp_, close_kernel_, {-1, -1}, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::erode(morph_tmp_, mask_, close_kernel_);
  }
}

void MotionDetector::extract_blobs(std::vector<vision::Blob>& blobs) {
  blobs.clear();
  const int n = cv::connectedComponentsWithStats(mask_, labels_, stats_, centroids_, 8, CV_32S);
  const double sx = static_cast<double>(input_size_.width) / working_size_.width;
  const double sy = static_cast<double>(input_size_.height) / working_size_.height;
  const double area_scale = sx * sy;
  for (int k = 1; k < n; ++k) {
    const int* st = stats_.ptr<int>(k);
    const int area = st[cv::CC_STAT_AREA];
    if (area < params_.differencing.min_area_px) continue;
    const int left = st[cv::CC_STAT_LEFT], top = st[cv::CC_STAT_TOP];
    const int width = st[cv::CC_STAT_WIDTH], height = st[cv::CC_STAT_HEIGHT];
    // Foot point (seed 001 §2.1: the ground position from the bottom of the blob): mean x
    // of the blob's pixels on its lowest row, which is the bottom row of its box.
    const int bottom = top + height - 1;
    const int* l = labels_.ptr<int>(bottom);
    long sum_x = 0, count = 0;
    for (int x = left; x < left + width; ++x) {
      if (l[x] == k) {
        sum_x += x;
        ++count;
      }
    }
    vision::Blob b;
    b.area_px = static_cast<int>(std::lround(area * area_scale));
    // Working pixel centre (x + 0.5)·s − 0.5 in input pixels.
    const double* c = centroids_.ptr<double>(k);
    b.centroid_px = {(c[0] + 0.5) * sx - 0.5, (c[1] + 0.5) * sy - 0.5};
    b.bottom_px = {(static_cast<double>(sum_x) / static_cast<double>(std::max(1L, count)) + 0.5) * sx - 0.5,
                   (bottom + 0.5) * sy - 0.5};
    const int x0 = static_cast<int>(std::lround(left * sx)), y0 = static_cast<int>(std::lround(top * sy));
    const int x1 = std::min(input_size_.width, static_cast<int>(std::lround((left + width) * sx)));
    const int y1 = std::min(input_size_.height, static_cast<int>(std::lround((top + height) * sy)));
    b.bounding_box = {x0, y0, x1 - x0, y1 - y0};
    blobs.push_back(b);
  }
  if (blobs.size() > idx(params_.max_blobs)) {
    // Keep the largest; stable so that equal areas keep raster order (determinism).
    std::stable_sort(blobs.begin(), blobs.end(),
                     [](const vision::Blob& a, const vision::Blob& b) { return a.area_px > b.area_px; });
    blobs.resize(idx(params_.max_blobs));
  }
}

bool MotionDetector::detect(const cv::Mat& frame, std::vector<vision::Blob>& blobs) {
  blobs.clear();
  if (frame.empty() || frame.depth() != CV_8U ||
      (frame.channels() != 1 && frame.channels() != 3 && frame.channels() != 4)) {
    return false;
  }
  if (frame.size() != input_size_) allocate(frame.size());
  to_working_grey(frame);
  const int slots = static_cast<int>(history_.size());
  frames_seen_ = std::min(frames_seen_ + 1, slots);
  if (frames_seen_ < 2) {
    mask_ = cv::Scalar(0);
    return true;
  }
  // The frame `lag` back, or the oldest one while the ring is filling.
  const int back = std::min(params_.frame_difference_lag, frames_seen_ - 1);
  const cv::Mat& previous = history_[idx((head_ - back + slots) % slots)];
  fuse_masks(previous);
  morphology();
  extract_blobs(blobs);
  return true;
}

}  // namespace argus::surveillance
