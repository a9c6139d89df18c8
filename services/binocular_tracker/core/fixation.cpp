#include "services/binocular_tracker/core/fixation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "common/core/error.hpp"
#include "common/vision/correlation.hpp"
#include "services/binocular_tracker/core/image_check.hpp"

namespace argus::gaze {

namespace {

void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw usage_error(std::string("FixationParams.") + field + ": " + rule);
}

/// acquire_moving_target: Gaussian σ [px] of the smoothing before the difference (chosen: 2 px,
/// the plaza's paving stones are 3-5 px); the background shift searched ± kShiftSteps ×
/// kShiftStepPx around the head's prediction (measured: the prediction 0.3 px off while the
/// head settles; a quarter px is below what the smoothed difference resolves).
constexpr double kAcquireBlurSigma = 2.0;
constexpr int kShiftSteps = 8;
/// A target narrower than max_template_width_px less this on each side gets the template
/// centred on it (room for a little background beside each edge) [px].
constexpr int kEdgeMarginPx = 4;
/// template_width: the widths tried, and the horizontal structure a template needs relative
/// to its vertical. Chosen: 16 px; 0.25 (a textured patch has about 1, the inside of the
/// plaza's striped walker 0.1).
constexpr int kWidthStepPx = 16;
constexpr double kMinHorizontalStructure = 0.25;
/// ... and at least this mean squared horizontal Sobel response (a flat patch has none).
/// Chosen: 16² (2 grey levels per px).
constexpr double kMinMeanSquaredGradient = 256.0;
constexpr double kShiftStepPx = 0.25;

Eigen::Vector2d centre(const cv::Mat& m) { return {(m.cols - 1) / 2.0, (m.rows - 1) / 2.0}; }

}  // namespace

void validate(const FixationParams& p) {
  require(p.template_px >= 5, "template_px", "must be >= 5");
  require(p.search_radius_px >= 1, "search_radius_px", "must be >= 1");
  require(std::isfinite(p.min_score) && p.min_score > -1.0 && p.min_score < 1.0, "min_score",
          "must be in (-1, 1)");
  require(std::isfinite(p.acquire_change_grey) && p.acquire_change_grey > 0.0, "acquire_change_grey",
          "must be finite and > 0");
  require(p.acquire_window_px >= 1, "acquire_window_px", "must be >= 1");
  require(p.acquire_min_moved_px >= 1, "acquire_min_moved_px", "must be >= 1");
  require(p.max_template_width_px >= p.template_px, "max_template_width_px", "must be >= template_px");
}

cv::Mat fovea_template(const cv::Mat& image, const FixationParams& params, const Eigen::Vector2d& offset_px,
                       int width_px) {
  const int w = width_px > 0 ? width_px : params.template_px, h = params.template_px;
  if (check_image(image) != Status::kOk || image.cols < w || image.rows < h || !offset_px.allFinite()) {
    return {};
  }
  if (offset_px.isZero() && w == h) {  // the exact pixels (the centred square of the seed)
    const cv::Rect r((image.cols - w) / 2, (image.rows - h) / 2, w, h);
    return image(r).clone();
  }
  const Eigen::Vector2d c = centre(image) + offset_px;
  if (c.x() - (w - 1) / 2.0 < 0.0 || c.y() - (h - 1) / 2.0 < 0.0 || c.x() + (w - 1) / 2.0 > image.cols - 1.0 ||
      c.y() + (h - 1) / 2.0 > image.rows - 1.0) {
    return {};
  }
  cv::Mat t;
  cv::getRectSubPix(image, cv::Size(w, h), cv::Point2f(static_cast<float>(c.x()), static_cast<float>(c.y())), t);
  return t;
}

int template_width(const cv::Mat& image, const Eigen::Vector2d& offset_px, const FixationParams& params) {
  const int h = params.template_px;
  if (check_image(image) != Status::kOk || !offset_px.allFinite() || image.rows < h) return h;
  const Eigen::Vector2d c = centre(image) + offset_px;
  const int y0 = static_cast<int>(std::lround(c.y() - (h - 1) / 2.0));
  if (y0 < 0 || y0 + h > image.rows) return h;
  cv::Mat band, gx, gy;
  image.rowRange(y0, y0 + h).convertTo(band, CV_32F);
  cv::Sobel(band, gx, CV_32F, 1, 0);
  cv::Sobel(band, gy, CV_32F, 0, 1);
  int widest = h;  // that fits in the image
  for (int w = h; w <= params.max_template_width_px; w += kWidthStepPx) {
    const int x0 = static_cast<int>(std::lround(c.x() - (w - 1) / 2.0));
    if (x0 < 0 || x0 + w > image.cols) break;
    widest = w;
    const cv::Rect r(x0, 0, w, h);
    const double sx = gx(r).dot(gx(r)), sy = gy(r).dot(gy(r));
    if (sx >= kMinHorizontalStructure * sy && sx >= kMinMeanSquaredGradient * static_cast<double>(r.area())) return w;
  }
  return widest;  // none has enough: the one with the most of the target's edges
}

TargetAcquisition acquire_moving_target(const cv::Mat& previous, const cv::Mat& current,
                                        const Eigen::Vector2d& predicted_shift_px, double join_gap_px,
                                        const FixationParams& params) {
  TargetAcquisition out;
  if (const Status s = check_images(previous, current); s != Status::kOk) {
    out.status = s;
    return out;
  }
  // Grey levels 0-255 (the threshold's unit), 8-bit or float (the tracker's own grey images,
  // vision::to_gray_f32), both of one type.
  if ((current.type() != CV_8UC1 && current.type() != CV_32FC1) || previous.type() != current.type()) {
    out.status = Status::kDegenerate;
    return out;
  }
  if (!std::isfinite(join_gap_px) || !predicted_shift_px.allFinite()) {
    out.status = Status::kNonFinite;
    return out;
  }
  const int band_h = std::min(params.template_px, current.rows);
  if (previous.size() != current.size() || current.cols < 3) {
    out.status = Status::kSizeMismatch;
    return out;
  }
  // The band: the template's rows through the centre, acquire_window_px columns each side.
  const Eigen::Vector2d c = centre(current);
  const int x0 = std::max(0, static_cast<int>(std::floor(c.x())) - params.acquire_window_px);
  const int x1 = std::min(current.cols, static_cast<int>(std::ceil(c.x())) + params.acquire_window_px + 1);
  const cv::Rect band(x0, (current.rows - band_h) / 2, x1 - x0, band_h);
  // The previous frame moved as the head moved the background, then differenced. Both are
  // smoothed: the renderer's (and a real sensor's) fine texture aliases differently after a
  // sub-pixel shift of the view and would read as motion everywhere; a walker's contrast with
  // the ground survives. The head's own prediction of the shift is refined to the one that
  // leaves the smallest median difference.
  cv::Mat cs;
  cv::GaussianBlur(current(band), cs, cv::Size(0, 0), kAcquireBlurSigma);
  cv::Mat blurred_previous;
  cv::GaussianBlur(previous, blurred_previous, cv::Size(0, 0), kAcquireBlurSigma);
  const auto difference_at = [&](double dx, double dy) {
    // Previous pixel (x − dx, y − dy) lands on (x, y); the band's pixels only.
    const cv::Matx23d m(1, 0, dx - band.x, 0, 1, dy - band.y);
    cv::Mat ps, diff;
    cv::warpAffine(blurred_previous, ps, m, band.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::absdiff(cs, ps, diff);
    diff.convertTo(diff, CV_32F);
    return diff;
  };
  // The shift's score: the median difference (the background is most of the band; the
  // target's edges, a minority, do not move the median).
  const auto median = [](const cv::Mat& diff) {
    std::vector<float> v(diff.begin<float>(), diff.end<float>());
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  cv::Mat best_diff;
  float lowest = std::numeric_limits<float>::max();
  for (int k = -kShiftSteps; k <= kShiftSteps; ++k) {
    const double dx = predicted_shift_px.x() + k * kShiftStepPx;
    cv::Mat d = difference_at(dx, predicted_shift_px.y());
    const float score = median(d);
    if (score < lowest) {
      lowest = score;
      best_diff = d;
      out.background_shift_px = Eigen::Vector2d(dx, predicted_shift_px.y());
    }
  }
  const cv::Mat moved = best_diff > params.acquire_change_grey;
  // Moved pixels per column. An upright target that moves changes whole columns of the band
  // (its edges); the background's residue after the compensation (parallax, aliasing) is
  // scattered: a column counts when at least half of it moved.
  cv::Mat per_column;
  cv::reduce(moved / 255, per_column, 0, cv::REDUCE_SUM, CV_32S);
  struct Group {
    int first = 0, last = 0, pixels = 0;
  };
  std::vector<Group> groups;
  const int gap = std::max(1, static_cast<int>(std::lround(join_gap_px)));
  const int min_column = std::max(1, band_h / 2);
  for (int x = 0; x < per_column.cols; ++x) {
    const int n = per_column.at<int>(0, x);
    if (n < min_column) continue;
    out.moved_px += n;
    if (!groups.empty() && x - groups.back().last <= gap) {
      groups.back().last = x;
      groups.back().pixels += n;
    } else {
      groups.push_back({x, x, n});
    }
  }
  if (groups.empty() || out.moved_px < params.acquire_min_moved_px) {
    out.status = Status::kDegenerate;
    return out;
  }
  // Nearest to the centre (0 when the centre is inside the group); ties: more pixels.
  const double cx = c.x() - x0;
  const auto distance = [&](const Group& g) {
    return std::max({0.0, g.first - cx, cx - g.last});
  };
  const Group* best = &groups.front();
  for (const Group& g : groups) {
    const double d = distance(g), db = distance(*best);
    if (d < db || (d == db && g.pixels > best->pixels)) best = &g;
  }
  // Centred on the target, so that the template (template_width) can hold both its edges; a
  // target wider than the widest template: the least move that puts the widest inside it
  // with a margin of a quarter of the template's height (the group spans where the target
  // was and is: the margin covers its motion between the frames, 6 px measured).
  out.width_px = best->last - best->first + 1;
  if (out.width_px + 2.0 * kEdgeMarginPx <= params.max_template_width_px) {
    out.offset_x_px = 0.5 * (best->first + best->last) - cx;
  } else {
    const double inside = 0.5 * params.max_template_width_px + 0.25 * params.template_px;
    const double lo = best->first + inside, hi = best->last - inside;
    out.offset_x_px = (lo <= hi ? std::clamp(cx, lo, hi) : 0.5 * (best->first + best->last)) - cx;
  }
  out.status = Status::kOk;
  return out;
}

FixationMeasurement measure_fixation(const cv::Mat& image, const cv::Mat& target_template,
                                     const Eigen::Vector2d& predicted_error_px,
                                     const FixationParams& params) {
  FixationMeasurement out;
  if (const Status s = check_images(image, target_template); s != Status::kOk) {
    out.status = s;
    return out;
  }
  if (!predicted_error_px.allFinite()) {
    out.status = Status::kNonFinite;
    return out;
  }
  // The search region: the template's footprint around the prediction, grown by the radius,
  // clipped to the image.
  const Eigen::Vector2d predicted = centre(image) + predicted_error_px;
  const double half_w = target_template.cols / 2.0 + params.search_radius_px;
  const double half_h = target_template.rows / 2.0 + params.search_radius_px;
  const int x0 = static_cast<int>(std::floor(std::max(-1.0, predicted.x() - half_w)));
  const int y0 = static_cast<int>(std::floor(std::max(-1.0, predicted.y() - half_h)));
  const int x1 = static_cast<int>(std::ceil(std::min(image.cols + 1.0, predicted.x() + half_w)));
  const int y1 = static_cast<int>(std::ceil(std::min(image.rows + 1.0, predicted.y() + half_h)));
  const cv::Rect region = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1) &
                          cv::Rect(0, 0, image.cols, image.rows);
  if (region.width < target_template.cols || region.height < target_template.rows) {
    out.status = Status::kSizeMismatch;
    return out;
  }
  const vision::CorrelationMatch m = vision::match_ncc(image(region), target_template);
  out.score = m.valid ? m.score : 0.0;
  if (!m.valid || !(m.score >= params.min_score)) {
    out.status = Status::kDegenerate;
    return out;
  }
  const Eigen::Vector2d found(region.x + static_cast<double>(m.centre_px.x),
                              region.y + static_cast<double>(m.centre_px.y));
  out.error_px = found - centre(image);
  out.status = Status::kOk;
  return out;
}

}  // namespace argus::gaze
