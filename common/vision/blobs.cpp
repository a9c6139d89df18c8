#include "common/vision/blobs.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/core/error.hpp"
#include "common/vision/image.hpp"

namespace argus::vision {

namespace {

void check_element(int px, const char* what) {
  if (px < 0 || (px != 0 && px % 2 == 0)) {
    throw usage_error(std::string("image differencing: ") + what + " must be 0 or odd and > 0");
  }
}

}  // namespace

cv::Mat motion_mask(const cv::Mat& frame_a, const cv::Mat& frame_b, const DifferencingParams& params) {
  if (!(params.lowpass_sigma_px >= 0.0)) throw usage_error("image differencing: lowpass_sigma_px must be >= 0");
  if (!(params.threshold > 0.0)) throw usage_error("image differencing: threshold must be > 0");
  check_element(params.open_px, "open_px");
  check_element(params.close_px, "close_px");
  cv::Mat a = to_gray_f32(frame_a, "frame A");
  cv::Mat b = to_gray_f32(frame_b, "frame B");
  require_same_size(a, b, "frame A", "frame B");
  if (params.lowpass_sigma_px > 0.0) {
    cv::GaussianBlur(a, a, cv::Size(0, 0), params.lowpass_sigma_px, params.lowpass_sigma_px, cv::BORDER_REPLICATE);
    cv::GaussianBlur(b, b, cv::Size(0, 0), params.lowpass_sigma_px, params.lowpass_sigma_px, cv::BORDER_REPLICATE);
  }
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  cv::Mat mask;
  cv::compare(diff, params.threshold, mask, cv::CMP_GT);
  if (params.open_px > 0) {
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_RECT, {params.open_px, params.open_px}));
  }
  if (params.close_px > 0) {
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_RECT, {params.close_px, params.close_px}), {-1, -1}, 1,
                     cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  return mask;
}

std::vector<Blob> find_blobs(const cv::Mat& mask, int min_area_px) {
  if (mask.empty() || mask.type() != CV_8UC1) throw usage_error("find_blobs: the mask must be a non-empty CV_8UC1 image");
  if (min_area_px < 1) throw usage_error("find_blobs: min_area_px must be >= 1");
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  // Bottom row and the sum of x on it, per label.
  std::vector<int> bottom(static_cast<std::size_t>(n), -1);
  std::vector<double> bottom_x(static_cast<std::size_t>(n), 0.0);
  std::vector<int> bottom_n(static_cast<std::size_t>(n), 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x) {
      if (l[x] == 0) continue;
      const auto k = static_cast<std::size_t>(l[x]);
      if (y > bottom[k]) {
        bottom[k] = y;
        bottom_x[k] = 0.0;
        bottom_n[k] = 0;
      }
      bottom_x[k] += x;
      ++bottom_n[k];
    }
  }
  std::vector<Blob> blobs;
  for (int k = 1; k < n; ++k) {
    const int area = stats.at<int>(k, cv::CC_STAT_AREA);
    if (area < min_area_px) continue;
    Blob b;
    b.area_px = area;
    b.centroid_px = {centroids.at<double>(k, 0), centroids.at<double>(k, 1)};
    b.bounding_box = {stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP),
                      stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT)};
    const auto kk = static_cast<std::size_t>(k);
    b.bottom_px = {bottom_x[kk] / bottom_n[kk], static_cast<double>(bottom[kk])};
    blobs.push_back(b);
  }
  return blobs;
}

std::vector<Blob> detect_moving_blobs(const cv::Mat& frame_a, const cv::Mat& frame_b, const DifferencingParams& params) {
  return find_blobs(motion_mask(frame_a, frame_b, params), params.min_area_px);
}

void fold_into(Blob& a, const Blob& b) {
  const double wa = a.area_px, wb = b.area_px, sum = std::max(1.0, wa + wb);
  a.centroid_px = (a.centroid_px * wa + b.centroid_px * wb) / sum;
  if (b.bottom_px.y > a.bottom_px.y + 0.5) {
    a.bottom_px = b.bottom_px;
  } else if (std::abs(b.bottom_px.y - a.bottom_px.y) <= 0.5) {
    a.bottom_px.x = (a.bottom_px.x * wa + b.bottom_px.x * wb) / sum;
  }
  a.bounding_box |= b.bounding_box;
  a.area_px += b.area_px;
  a.moving_px += b.moving_px;
}

}  // namespace argus::vision
