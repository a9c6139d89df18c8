#pragma once
// Brings any decoded frame to what argus publishes: 8-bit, bgr8 / rgb8 / mono8, optionally
// resized. Pure; `out` is reused across frames.

#include <opencv2/core.hpp>

#include <string>

namespace argus::camera {

enum class Encoding { kKeep, kBgr8, kRgb8, kMono8 };

struct FrameFormat {
  int width_px = 0;   ///< 0 = keep the source size (with height_px 0)
  int height_px = 0;
  Encoding encoding = Encoding::kKeep;
};

/// Converts `in` (8 or 16 bit, 1, 3 or 4 channels, BGR order as OpenCV decodes) into `out`.
/// Returns the ROS encoding name of `out`. Throws cv::Exception for an empty or unsupported
/// input (the caller counts it as a failed frame).
std::string format_frame(const cv::Mat& in, const FrameFormat& format, cv::Mat& out);

}  // namespace argus::camera
