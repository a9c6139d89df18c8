#include "services/binocular_tracker/core/fixation.hpp"

#include <cmath>
#include <string>

#include "common/core/error.hpp"
#include "common/vision/correlation.hpp"
#include "services/binocular_tracker/core/image_check.hpp"

namespace argus::gaze {

namespace {

void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw usage_error(std::string("FixationParams.") + field + ": " + rule);
}

Eigen::Vector2d centre(const cv::Mat& m) { return {(m.cols - 1) / 2.0, (m.rows - 1) / 2.0}; }

}  // namespace

void validate(const FixationParams& p) {
  require(p.template_px >= 5, "template_px", "must be >= 5");
  require(p.search_radius_px >= 1, "search_radius_px", "must be >= 1");
  require(std::isfinite(p.min_score) && p.min_score > -1.0 && p.min_score < 1.0, "min_score",
          "must be in (-1, 1)");
}

cv::Mat fovea_template(const cv::Mat& image, const FixationParams& params) {
  if (check_image(image) != Status::kOk || image.cols < params.template_px ||
      image.rows < params.template_px) {
    return {};
  }
  const cv::Rect r((image.cols - params.template_px) / 2, (image.rows - params.template_px) / 2,
                   params.template_px, params.template_px);
  return image(r).clone();
}

FixationMeasurement measure_fixation(const cv::Mat& image, const cv::Mat& target_template,
                                     const Eigen::Vector2d& predicted_error_px,
                                     const FixationParams& params) {
  FixationMeasurement out;
  for (const cv::Mat* m : {&image, &target_template}) {
    const Status s = check_image(*m);
    if (s != Status::kOk) {
      out.status = s;
      return out;
    }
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
