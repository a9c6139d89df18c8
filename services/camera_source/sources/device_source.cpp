#include "services/camera_source/sources/device_source.hpp"

#include <sstream>

#include "common/core/error.hpp"

namespace argus::camera {

namespace {
constexpr int kMaxDeviceFailures = 100;  // reads in a row that fail before the device is lost
}

DeviceSource::DeviceSource(int index) : index_(index) {
  if (!capture_.open(index_, cv::CAP_V4L2)) {
    throw usage_error("camera device " + std::to_string(index_) + " (/dev/video" +
                      std::to_string(index_) + ") cannot be opened: is it connected, and may " +
                      "this user read it (group 'video')?");
  }
}

ReadResult DeviceSource::read(cv::Mat& out) {
  if (capture_.read(out) && !out.empty()) {
    consecutive_failures_ = 0;
    return ReadResult::kFrame;
  }
  if (++consecutive_failures_ >= kMaxDeviceFailures) {
    throw runtime_error("camera device " + std::to_string(index_) + " delivered no frame in " +
                        std::to_string(kMaxDeviceFailures) + " reads: device lost");
  }
  return ReadResult::kFailed;
}

std::string DeviceSource::describe() const {
  std::ostringstream out;
  out << "device /dev/video" << index_ << " (" << capture_.get(cv::CAP_PROP_FRAME_WIDTH) << "x"
      << capture_.get(cv::CAP_PROP_FRAME_HEIGHT) << ")";
  return out.str();
}

}  // namespace argus::camera
