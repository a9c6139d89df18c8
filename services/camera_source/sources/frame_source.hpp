#pragma once
// A camera back-end: something that yields frames one at a time. New back-ends (the synthetic
// world renderer of the scenarios) implement this interface and register in source_spec.cpp.

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace argus::camera {

enum class ReadResult {
  kFrame,   ///< `out` holds a frame
  kFailed,  ///< a frame could not be decoded or read; it is skipped (the caller counts it)
  kEnd,     ///< no more frames
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Reads the next frame into `out` (any 8/16-bit, 1/3/4-channel image; format_frame()
  /// normalises it).
  virtual ReadResult read(cv::Mat& out) = 0;
  /// Starts again from the first frame; false if the source cannot (a live device).
  virtual bool rewind() = 0;
  /// What it reads, for logs: "video vtest.avi (768x576, 795 frames, 10 fps)".
  [[nodiscard]] virtual std::string describe() const = 0;
  /// Frames the source announces (a video header, a folder listing); nullopt if unknown.
  [[nodiscard]] virtual std::optional<int64_t> announced_frames() const { return std::nullopt; }
};

}  // namespace argus::camera
