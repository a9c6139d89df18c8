#pragma once
// synthetic:moving_texture as a FrameSource: frame k of the MovingTexture scene. Endless.

#include "services/camera_source/core/moving_texture.hpp"
#include "services/camera_source/sources/frame_source.hpp"

namespace argus::camera {

class SyntheticSource : public FrameSource {
 public:
  explicit SyntheticSource(const MovingTextureParams& params) : scene_(params) {}
  ReadResult read(cv::Mat& out) override {
    scene_.render(next_++, out);
    return ReadResult::kFrame;
  }
  bool rewind() override {
    next_ = 0;
    return true;
  }
  [[nodiscard]] std::string describe() const override;

 private:
  MovingTexture scene_;
  int64_t next_ = 0;
};

}  // namespace argus::camera
