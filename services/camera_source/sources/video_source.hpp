#pragma once
// A video file through OpenCV's FFmpeg back-end. Frames that fail to decode are skipped and
// reported; a run of failures at the end (a truncated file) ends the stream.

#include <opencv2/videoio.hpp>

#include "services/camera_source/sources/frame_source.hpp"

namespace argus::camera {

class VideoSource : public FrameSource {
 public:
  VideoSource(const std::string& path, int max_consecutive_failures);
  ReadResult read(cv::Mat& out) override;
  bool rewind() override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] std::optional<int64_t> announced_frames() const override;

 private:
  void open();

  std::string path_;
  int max_failures_;
  cv::VideoCapture capture_;
  int held_failures_ = 0;       // failed reads since the last good frame: skips or the end
  int confirmed_failures_ = 0;  // skips confirmed by a later good frame, still to report
};

}  // namespace argus::camera
