#pragma once
// A V4L2 camera (/dev/videoN) through OpenCV.

#include <opencv2/videoio.hpp>

#include "services/camera_source/sources/frame_source.hpp"

namespace argus::camera {

class DeviceSource : public FrameSource {
 public:
  explicit DeviceSource(int index);
  ReadResult read(cv::Mat& out) override;
  bool rewind() override { return false; }
  [[nodiscard]] std::string describe() const override;

 private:
  int index_;
  cv::VideoCapture capture_;
  int consecutive_failures_ = 0;
};

}  // namespace argus::camera
