#pragma once
// Image files of a folder in name order (png, jpg, jpeg, bmp, tif, tiff, ppm, pgm, pnm, webp).
// A file that does not decode is skipped and reported.

#include <string>
#include <vector>

#include "services/camera_source/sources/frame_source.hpp"

namespace argus::camera {

class FolderSource : public FrameSource {
 public:
  explicit FolderSource(const std::string& folder);
  ReadResult read(cv::Mat& out) override;
  bool rewind() override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] std::optional<int64_t> announced_frames() const override;
  /// The file read last (for the log line of a failure).
  [[nodiscard]] const std::string& last_file() const { return last_file_; }

 private:
  std::string folder_;
  std::vector<std::string> files_;
  size_t next_ = 0;
  std::string last_file_;
};

}  // namespace argus::camera
