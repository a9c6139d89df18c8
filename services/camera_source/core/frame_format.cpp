#include "services/camera_source/core/frame_format.hpp"

#include <opencv2/imgproc.hpp>

namespace argus::camera {

std::string format_frame(const cv::Mat& in, const FrameFormat& format, cv::Mat& out) {
  CV_Assert(!in.empty());
  const int ch = in.channels();
  CV_Assert(ch == 1 || ch == 3 || ch == 4);
  CV_Assert(in.depth() == CV_8U || in.depth() == CV_16U);

  cv::Mat eight;
  if (in.depth() == CV_16U) {
    in.convertTo(eight, CV_8U, 1.0 / 257.0);  // full 16-bit range onto 8 bits
  } else {
    eight = in;
  }

  Encoding enc = format.encoding;
  if (enc == Encoding::kKeep) enc = ch == 1 ? Encoding::kMono8 : Encoding::kBgr8;

  cv::Mat converted;
  switch (enc) {
    case Encoding::kMono8:
      if (ch == 1) converted = eight;
      else cv::cvtColor(eight, converted, ch == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
      break;
    case Encoding::kBgr8:
      if (ch == 3) converted = eight;
      else cv::cvtColor(eight, converted, ch == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGRA2BGR);
      break;
    case Encoding::kRgb8:
      cv::cvtColor(eight, converted,
                   ch == 1 ? cv::COLOR_GRAY2RGB : (ch == 3 ? cv::COLOR_BGR2RGB : cv::COLOR_BGRA2RGB));
      break;
    case Encoding::kKeep:
      break;
  }

  const bool resize = format.width_px > 0 && format.height_px > 0 &&
                      (format.width_px != converted.cols || format.height_px != converted.rows);
  if (resize) {
    // INTER_AREA averages when shrinking (no aliasing); linear when enlarging.
    const bool shrink = format.width_px < converted.cols;
    cv::resize(converted, out, cv::Size(format.width_px, format.height_px), 0, 0,
               shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  } else if (converted.data == in.data) {
    in.copyTo(out);  // `in` belongs to the source and may be overwritten by its next read
  } else {
    out = converted;
  }

  switch (enc) {
    case Encoding::kMono8: return "mono8";
    case Encoding::kRgb8: return "rgb8";
    default: return "bgr8";
  }
}

}  // namespace argus::camera
