#include "services/binocular_tracker/core/image_check.hpp"

namespace argus::gaze {

Status check_image(const cv::Mat& image) {
  if (image.empty()) return Status::kEmptyInput;
  const int depth = image.depth(), channels = image.channels();
  if (depth != CV_8U && depth != CV_16U && depth != CV_32F) return Status::kDegenerate;
  if (channels != 1 && channels != 3 && channels != 4) return Status::kDegenerate;
  if (depth == CV_32F && !cv::checkRange(image)) return Status::kNonFinite;
  return Status::kOk;
}

Status check_images(const cv::Mat& a, const cv::Mat& b) {
  const Status s = check_image(a);
  return s != Status::kOk ? s : check_image(b);
}

}  // namespace argus::gaze
