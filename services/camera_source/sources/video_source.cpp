#include "services/camera_source/sources/video_source.hpp"

#include <filesystem>
#include <sstream>

#include "common/core/error.hpp"

namespace argus::camera {

VideoSource::VideoSource(const std::string& path, int max_consecutive_failures)
    : path_(path), max_failures_(max_consecutive_failures) {
  if (!std::filesystem::is_regular_file(path_)) {
    throw usage_error("video file '" + path_ + "' does not exist or is not a file");
  }
  open();
}

void VideoSource::open() {
  capture_.open(path_, cv::CAP_FFMPEG);
  if (!capture_.isOpened()) {
    throw usage_error("video file '" + path_ + "' cannot be opened (not a video OpenCV can decode)");
  }
  held_failures_ = 0;
  confirmed_failures_ = 0;
}

ReadResult VideoSource::read(cv::Mat& out) {
  // A failed read is either a corrupt frame (more frames follow) or the end of a truncated
  // stream. Failures are held back until a later frame decodes: then they were real skips
  // and are reported, one per call, after that frame. At the end they are not frames.
  if (confirmed_failures_ > 0) {
    --confirmed_failures_;
    return ReadResult::kFailed;
  }
  for (;;) {
    bool ok = false;
    try {
      ok = capture_.read(out) && !out.empty();
    } catch (const cv::Exception&) {
      ok = false;
    }
    if (ok) {
      confirmed_failures_ = held_failures_;
      held_failures_ = 0;
      return ReadResult::kFrame;
    }
    ++held_failures_;
    const auto announced = announced_frames();
    const double pos = capture_.get(cv::CAP_PROP_POS_FRAMES);
    const bool more_announced = announced && pos + 1 < static_cast<double>(*announced);
    if (!more_announced || held_failures_ >= max_failures_) {
      held_failures_ = 0;
      return ReadResult::kEnd;
    }
  }
}

bool VideoSource::rewind() {
  capture_.release();
  open();
  return true;
}

std::string VideoSource::describe() const {
  std::ostringstream out;
  out << "video " << path_ << " (" << capture_.get(cv::CAP_PROP_FRAME_WIDTH) << "x"
      << capture_.get(cv::CAP_PROP_FRAME_HEIGHT);
  if (const auto n = announced_frames()) out << ", " << *n << " frames";
  const double fps = capture_.get(cv::CAP_PROP_FPS);
  if (fps > 0) out << ", " << fps << " fps";
  out << ")";
  return out.str();
}

std::optional<int64_t> VideoSource::announced_frames() const {
  const double n = capture_.get(cv::CAP_PROP_FRAME_COUNT);
  if (n > 0) return static_cast<int64_t>(n);
  return std::nullopt;
}

}  // namespace argus::camera
