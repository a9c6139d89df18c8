#include "common/convert/image.hpp"

#include <cstring>

namespace argus::convert {

int cv_type_of(const std::string& encoding) {
  if (encoding == "bgr8" || encoding == "rgb8") return CV_8UC3;
  if (encoding == "mono8") return CV_8UC1;
  return -1;
}

void to_msg(const cv::Mat& image, const std::string& encoding, msg::Image& out) {
  CV_Assert(image.depth() == CV_8U && image.type() == cv_type_of(encoding));
  const auto row_bytes = static_cast<size_t>(image.cols) * image.elemSize();
  const auto rows = static_cast<size_t>(image.rows);
  out.width_px(static_cast<uint32_t>(image.cols));
  out.height_px(static_cast<uint32_t>(image.rows));
  out.encoding(encoding);
  out.step_bytes(static_cast<uint32_t>(row_bytes));
  auto& data = out.data();
  data.resize(row_bytes * rows);
  if (image.isContinuous()) {
    std::memcpy(data.data(), image.data, row_bytes * rows);
  } else {
    for (size_t r = 0; r < rows; ++r) {
      std::memcpy(data.data() + r * row_bytes, image.ptr(static_cast<int>(r)), row_bytes);
    }
  }
}

cv::Mat view(const msg::Image& image, std::string* error) {
  const std::string encoding = image.encoding().to_string();
  const int type = cv_type_of(encoding);
  if (type < 0) {
    *error = "unknown encoding '" + encoding + "'";
    return {};
  }
  const size_t elem = static_cast<size_t>(CV_ELEM_SIZE(type));
  const size_t row_bytes = static_cast<size_t>(image.width_px()) * elem;
  if (image.width_px() == 0 || image.height_px() == 0) {
    *error = "empty image " + std::to_string(image.width_px()) + "x" +
             std::to_string(image.height_px());
    return {};
  }
  if (image.step_bytes() < row_bytes) {
    *error = "step " + std::to_string(image.step_bytes()) + " B is shorter than a row (" +
             std::to_string(row_bytes) + " B)";
    return {};
  }
  const size_t need = static_cast<size_t>(image.step_bytes()) * image.height_px();
  if (image.data().size() < need) {
    *error = "data has " + std::to_string(image.data().size()) + " B, " + std::to_string(need) +
             " B needed for " + std::to_string(image.width_px()) + "x" +
             std::to_string(image.height_px()) + " " + encoding;
    return {};
  }
  // cv::Mat does not modify the bytes through a const view; the cast only fits its API.
  return cv::Mat(static_cast<int>(image.height_px()), static_cast<int>(image.width_px()), type,
                 const_cast<uint8_t*>(image.data().data()), image.step_bytes());
}

}  // namespace argus::convert
