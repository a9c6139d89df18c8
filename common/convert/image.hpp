#pragma once
// msg::Image <-> cv::Mat. Encodings are the ROS names; argus publishes bgr8, rgb8 and mono8.

#include <opencv2/core.hpp>

#include <string>

#include "argus/msg/sensor.h"

namespace argus::convert {

/// OpenCV type of an encoding (CV_8UC3 for bgr8/rgb8, CV_8UC1 for mono8); -1 if unknown.
[[nodiscard]] int cv_type_of(const std::string& encoding);

/// Fills `out` (header untouched) from a continuous or strided 8-bit image. `encoding` must
/// match the channel count. Reuses out.data()'s capacity: no allocation once warm.
void to_msg(const cv::Mat& image, const std::string& encoding, msg::Image& out);

/// A cv::Mat header over the message's bytes (no copy), or an empty Mat with `error` set
/// when the message is inconsistent: unknown encoding, step shorter than a row, data
/// shorter than height * step. The Mat is valid while `image` lives and is not modified.
[[nodiscard]] cv::Mat view(const msg::Image& image, std::string* error);

}  // namespace argus::convert
