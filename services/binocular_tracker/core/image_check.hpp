#pragma once
// Data checks on images before they reach argus_vision, whose functions throw argus::Error
// (usage) on bad images. In the gaze core a bad camera frame is data, not usage: it becomes
// a Status (status.hpp) instead of an exception.

#include <opencv2/core.hpp>

#include "services/binocular_tracker/core/status.hpp"

namespace argus::gaze {

/// kOk for a non-empty image that argus_vision accepts (8U, 16U or 32F; 1, 3 or 4 channels;
/// no NaN/inf); kEmptyInput for an empty one; kNonFinite for NaN/inf; kDegenerate for an
/// unsupported depth or channel count.
[[nodiscard]] Status check_image(const cv::Mat& image);

/// check_image of a pair: the first one's error, else the second's, else kOk.
[[nodiscard]] Status check_images(const cv::Mat& a, const cv::Mat& b);

}  // namespace argus::gaze
