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

// Grey-level threshold in 8.8 fixed point, for differences in 8.8 (the gain makes them
// fractional).
int threshold8(double t) { return static_cast<int>(std::lround(t * 256.0)); }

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
  gains_.assign(history_.size(), 1.0);
}

void MotionDetector::reset() {
  head_ = -1;
  frames_seen_ = 0;
  input_size_ = {};
  gain_ = 1.0;
}

void MotionDetector::allocate(cv::Size input_size) {
  input_size_ = input_size;
  const int s = params_.downscale;
  working_size_ = {std::max(1, input_size.width / s), std::max(1, input_size.height / s)};
  for (auto& h : history_) h.create(working_size_, CV_8UC1);
  background_.create(working_size_, CV_16UC1);
  still_frames_.create(working_size_, CV_8UC1);
  still_frames_ = cv::Scalar(0);
  keep_.create(working_size_, CV_8UC1);
  moving_.create(working_size_, CV_8UC1);
  moving_ = cv::Scalar(0);
  mask_.create(working_size_, CV_8UC1);
  mask_ = cv::Scalar(0);
  morph_tmp_.create(working_size_, CV_8UC1);
  head_ = -1;
  frames_seen_ = 0;
  gain_ = 1.0;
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

// The global gain: frame / background summed over the pixels that were background in the
// previous frame (every second row and column is enough), so that a flicker or a light
// switched on moves the expectation, not the foreground. Too few such pixels: 1.
void MotionDetector::estimate_gain() {
  if (!params_.gain_compensation) {
    gain_ = 1.0;
    return;
  }
  const cv::Mat& current = history_[idx(head_)];
  uint64_t sum_c = 0, sum_b = 0, n = 0;
  for (int y = 0; y < working_size_.height; y += 2) {
    const uint8_t* c = current.ptr<uint8_t>(y);
    const uint16_t* bg = background_.ptr<uint16_t>(y);
    const uint8_t* fg = mask_.ptr<uint8_t>(y);
    for (int x = 0; x < working_size_.width; x += 2) {
      const uint64_t use = fg[x] == 0 ? 1 : 0;
      sum_c += use * c[x];
      sum_b += use * bg[x];
      n += use;
    }
  }
  const uint64_t sampled = static_cast<uint64_t>((working_size_.height + 1) / 2) * static_cast<uint64_t>((working_size_.width + 1) / 2);
  // Less than a tenth of the view is background (a crowd): the last estimate holds (after a
  // lasting light change the gain stays away from 1, and falling back to 1 would turn the
  // whole view into foreground).
  if (n * 10 < sampled || sum_b == 0) return;
  gain_ = std::clamp(256.0 * static_cast<double>(sum_c) / static_cast<double>(sum_b), 0.5, 2.0);
}

void MotionDetector::draw_keep(std::span<const cv::Rect2d> keep) {
  keep_ = cv::Scalar(0);
  const double s = params_.downscale;
  const cv::Rect image({0, 0}, working_size_);
  const cv::Rect2d input(0, 0, input_size_.width, input_size_.height);
  for (const cv::Rect2d& box : keep) {
    if (!(box.width > 0 && box.height > 0) || !std::isfinite(box.x + box.y + box.width + box.height)) continue;
    const cv::Rect2d r = box & input;  // a coasting track's box may be anywhere: clip before the casts
    if (r.empty()) continue;
    const cv::Rect w(cv::Point(static_cast<int>(std::floor(r.x / s)), static_cast<int>(std::floor(r.y / s))),
                     cv::Point(static_cast<int>(std::ceil((r.x + r.width) / s)),
                               static_cast<int>(std::ceil((r.y + r.height) / s))));
    const cv::Rect in = w & image;
    if (!in.empty()) keep_(in) = cv::Scalar(0xFF);
  }
}

// One pass over the pixels: frame-to-frame change, foreground against gain x background,
// shadows, and the background's update: learnt where background, absorbed where foreground
// has stood unchanged for background_absorb_frames outside the kept boxes, untouched under
// the rest of the foreground (the selective update).
void MotionDetector::fuse_masks(const cv::Mat& previous) {
  const cv::Mat& current = history_[idx(head_)];
  const int t_ff8 = threshold8(params_.differencing.threshold);
  const int t_bg8 = threshold8(params_.background_threshold);
  const int n_absorb = params_.background_absorb_frames;
  const bool use_bg = params_.background;
  // Fixed point: gain in 8.8, its inverse in 16.16, learning rate and shadow ratios in 0.16.
  const int g8 = static_cast<int>(std::lround(gain_ * 256.0));
  const int inv_g16 = static_cast<int>(std::lround(65536.0 / gain_));
  const int rate16 = std::max(1, static_cast<int>(std::lround(params_.background_learning_rate * 65536.0)));
  const bool shadows = params_.shadow_ratio_min > 0.0;
  const int shadow_lo16 = static_cast<int>(std::lround(params_.shadow_ratio_min * 65536.0));
  const int shadow_hi16 = static_cast<int>(std::lround(params_.shadow_ratio_max * 65536.0));
  // The frame `lag` back scaled to this frame's gain: a light switched on changes every
  // pixel, but moves none.
  const int step8 = static_cast<int>(std::lround(256.0 * gain_ / std::max(1e-3, previous_gain_)));
  const int w = working_size_.width;
  for (int y = 0; y < working_size_.height; ++y) {
    const uint8_t* c = current.ptr<uint8_t>(y);
    const uint8_t* p = previous.ptr<uint8_t>(y);
    uint16_t* bg = background_.ptr<uint16_t>(y);
    uint8_t* st = still_frames_.ptr<uint8_t>(y);
    const uint8_t* keep = keep_.ptr<uint8_t>(y);
    uint8_t* mv = moving_.ptr<uint8_t>(y);
    uint8_t* out = mask_.ptr<uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const int cx = c[x];
      const bool moving = std::abs((cx << 8) - p[x] * step8) > t_ff8;
      mv[x] = moving ? 0xFF : 0;
      if (!use_bg) {
        out[x] = mv[x];
        continue;
      }
      const int b = bg[x];                      // 8.8, gain-normalised
      const int expect8 = (b * g8) >> 8;        // 8.8, this frame's gain
      const int d8 = (cx << 8) - expect8;
      bool fg = std::abs(d8) > t_bg8;
      if (fg && shadows && d8 < 0) {
        // ratio = c / expected, in 0.16: c·2^24 / expect8 (expect8 > 0 since d8 < 0 <= c)
        const int64_t ratio16 = (static_cast<int64_t>(cx) << 24) / expect8;
        fg = !(ratio16 >= shadow_lo16 && ratio16 <= shadow_hi16);
      }
      out[x] = fg ? 0xFF : 0;
      const int c_norm = (cx * inv_g16) >> 8;   // 8.8, gain removed
      if (!fg) {
        const int64_t step = (static_cast<int64_t>(c_norm - b) * rate16) >> 16;  // can exceed int
        bg[x] = static_cast<uint16_t>(std::clamp<int64_t>(b + step, 0, 65535));
        st[x] = 0;
      } else if (keep[x] || moving) {
        st[x] = 0;
      } else if (st[x] + 1 >= n_absorb) {
        bg[x] = static_cast<uint16_t>(std::clamp(c_norm, 0, 65535));  // still too long: it is background now
        st[x] = 0;
      } else {
        ++st[x];
      }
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
  // Changed pixels per component, in one pass.
  moving_count_.assign(idx(std::max(n, 1)), 0);
  for (int y = 0; y < working_size_.height; ++y) {
    const int* l = labels_.ptr<int>(y);
    const uint8_t* mv = moving_.ptr<uint8_t>(y);
    for (int x = 0; x < working_size_.width; ++x) moving_count_[idx(l[x])] += mv[x] & 1;
  }
  const double sx = static_cast<double>(input_size_.width) / working_size_.width;
  const double sy = static_cast<double>(input_size_.height) / working_size_.height;
  const double area_scale = sx * sy;
  // Parts smaller than the minimum area may still be a head or a foot of a larger object:
  // only specks below a quarter of it are dropped before grouping.
  const bool grouping = params_.group_gap_frac > 0.0;
  const int keep_area = grouping ? std::max(1, params_.differencing.min_area_px / 4) : params_.differencing.min_area_px;
  for (int k = 1; k < n; ++k) {
    const int* st = stats_.ptr<int>(k);
    const int area = st[cv::CC_STAT_AREA];
    if (area < keep_area) continue;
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
    // Also inside the kept boxes: the place a tracked person has just left is in their box
    // (skipping the test there kept such ghosts, and tracks on them: MOTA 0.50 -> 0.29 on the
    // tuned sets). The price: a tracked person who stands still before a background with
    // more edges than their own outline is taken for a ghost.
    if (params_.ghost_edge_ratio > 0.0 && moving_count_[idx(k)] * 50 < area &&
        is_ghost(k, cv::Rect(left, top, width, height))) {
      absorb(k, cv::Rect(left, top, width, height));
      ++ghosts_;
      continue;
    }
    vision::Blob b;
    b.area_px = static_cast<int>(std::lround(area * area_scale));
    b.moving_px = static_cast<int>(std::lround(moving_count_[idx(k)] * area_scale));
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
  if (grouping) {
    group_parts(blobs);
    const int min_area = static_cast<int>(std::lround(params_.differencing.min_area_px * area_scale));
    std::erase_if(blobs, [&](const vision::Blob& b) { return b.area_px < min_area; });
  }
  if (blobs.size() > idx(params_.max_blobs)) {
    // Keep the largest; stable so that equal areas keep raster order (determinism).
    std::stable_sort(blobs.begin(), blobs.end(),
                     [](const vision::Blob& a, const vision::Blob& b) { return a.area_px > b.area_px; });
    blobs.resize(idx(params_.max_blobs));
  }
}

// A still component is a ghost when the frame has fewer edges along its outline than the
// background has there: a person who stands has an outline in the frame (their contrast to
// the scene); the place where someone stood in the background's memory has its outline in
// the background and none in the frame (the scene is uniform there now). Central differences
// on the low-passed frame and on the background (at this frame's gain), summed over the
// component's boundary pixels (4-neighbours not all in it).
bool MotionDetector::is_ghost(int label, const cv::Rect& box) const {
  const cv::Mat& current = history_[idx(head_)];
  const int w = working_size_.width, h = working_size_.height;
  const auto at_c = [&](int x, int y) { return static_cast<int>(current.ptr<uint8_t>(std::clamp(y, 0, h - 1))[std::clamp(x, 0, w - 1)]); };
  const auto at_b = [&](int x, int y) { return static_cast<int>(background_.ptr<uint16_t>(std::clamp(y, 0, h - 1))[std::clamp(x, 0, w - 1)]); };
  const auto label_at = [&](int x, int y) { return x < 0 || y < 0 || x >= w || y >= h ? 0 : labels_.ptr<int>(y)[x]; };
  int64_t edge_c = 0, edge_b = 0;  // frame: grey levels; background: 8.8
  for (int y = box.y; y < box.y + box.height; ++y) {
    const int* l = labels_.ptr<int>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (l[x] != label) continue;
      if (label_at(x - 1, y) == label && label_at(x + 1, y) == label && label_at(x, y - 1) == label &&
          label_at(x, y + 1) == label) {
        continue;
      }
      edge_c += std::abs(at_c(x + 1, y) - at_c(x - 1, y)) + std::abs(at_c(x, y + 1) - at_c(x, y - 1));
      edge_b += std::abs(at_b(x + 1, y) - at_b(x - 1, y)) + std::abs(at_b(x, y + 1) - at_b(x, y - 1));
    }
  }
  return static_cast<double>(edge_c) * 256.0 < params_.ghost_edge_ratio * gain_ * static_cast<double>(edge_b);
}

// The component's pixels become background now (gain removed), and leave the mask.
void MotionDetector::absorb(int label, const cv::Rect& box) {
  const cv::Mat& current = history_[idx(head_)];
  const double inv_gain = 256.0 / gain_;
  for (int y = box.y; y < box.y + box.height; ++y) {
    const int* l = labels_.ptr<int>(y);
    const uint8_t* c = current.ptr<uint8_t>(y);
    uint16_t* bg = background_.ptr<uint16_t>(y);
    uint8_t* m = mask_.ptr<uint8_t>(y);
    uint8_t* st = still_frames_.ptr<uint8_t>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (l[x] != label) continue;
      bg[x] = static_cast<uint16_t>(std::clamp(std::lround(c[x] * inv_gain), 0L, 65535L));
      m[x] = 0;
      st[x] = 0;
    }
  }
}

// Parts of one object stacked in a column: merged while any pair qualifies (a head, a coat
// and legs come apart where the clothes match the scene behind). Pairs in raster order, so
// the result does not depend on anything but the blobs. Above 256 blobs (a flickering view)
// nothing is grouped: the quadratic pass would cost more than the frame.
void MotionDetector::group_parts(std::vector<vision::Blob>& blobs) const {
  if (blobs.size() > 256) return;
  const double gap_frac = params_.group_gap_frac, max_wh = params_.group_max_width_over_height;
  const auto joinable = [&](const cv::Rect& a, const cv::Rect& b) {
    const int overlap_x = std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x);
    if (2 * overlap_x < std::min(a.width, b.width)) return false;
    const int gap_y = std::max(a.y, b.y) - std::min(a.y + a.height, b.y + b.height);
    if (gap_y > gap_frac * std::max(a.height, b.height)) return false;
    const cv::Rect u = a | b;
    return u.width <= max_wh * u.height;
  };
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < blobs.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < blobs.size(); ++j) {
        if (joinable(blobs[i].bounding_box, blobs[j].bounding_box)) {
          vision::fold_into(blobs[i], blobs[j]);
          blobs.erase(blobs.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
          break;
        }
      }
    }
  }
}

bool MotionDetector::detect(const cv::Mat& frame, std::vector<vision::Blob>& blobs, std::span<const cv::Rect2d> keep) {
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
    // The first frame is the first background (what is in it, people too, until they move
    // away and their "ghost" is absorbed: background_absorb_frames).
    history_[idx(head_)].convertTo(background_, CV_16UC1, 256.0);
    gains_[idx(head_)] = 1.0;
    mask_ = cv::Scalar(0);
    return true;
  }
  // The frame `lag` back, or the oldest one while the ring is filling.
  const int back = std::min(params_.frame_difference_lag, frames_seen_ - 1);
  const cv::Mat& previous = history_[idx((head_ - back + slots) % slots)];
  estimate_gain();
  gains_[idx(head_)] = gain_;
  previous_gain_ = gains_[idx((head_ - back + slots) % slots)];
  draw_keep(keep);
  fuse_masks(previous);
  morphology();
  extract_blobs(blobs);
  return true;
}

}  // namespace argus::surveillance
