#pragma once
// "--source video:PATH | folder:PATH | device:N | synthetic:NAME" and the factory.

#include <memory>
#include <string>

#include "services/camera_source/core/moving_texture.hpp"
#include "services/camera_source/core/world_view.hpp"
#include "services/camera_source/sources/frame_source.hpp"

namespace argus::camera {

struct SourceSpec {
  enum class Kind { kVideo, kFolder, kDevice, kSynthetic };
  Kind kind = Kind::kSynthetic;
  std::string argument;  ///< path, device index or synthetic scene name
};

/// Parses a source string; throws a usage error naming the accepted forms.
[[nodiscard]] SourceSpec parse_source_spec(const std::string& text);

struct SourceParams {
  int max_consecutive_failures = 25;  ///< video: failed reads in a row taken as the end
  MovingTextureParams moving_texture;
  WorldViewParams world_view;  ///< synthetic world scenes
  double rate_hz = 30;         ///< scene time step of fixed world cameras
};

/// Opens the source. A missing file, an empty folder, a device that does not open or an
/// unknown scene throws a usage error (exit 2) that says what to do.
[[nodiscard]] std::unique_ptr<FrameSource> open_source(const SourceSpec& spec,
                                                       const SourceParams& params);

/// Synthetic scenes this build knows.
inline constexpr const char* kSyntheticScenes[] = {"moving_texture", "plaza_wide", "city_forward",
                                                   "stereo_head"};

/// Scenes rendered from a head state: the two eyes of the binocular head.
[[nodiscard]] inline bool is_head_driven(const SourceSpec& s) {
  return s.kind == SourceSpec::Kind::kSynthetic && s.argument == "stereo_head";
}

/// Scenes rendered from a vehicle or head state (the node drives them, not a FrameSource).
[[nodiscard]] inline bool is_state_driven(const SourceSpec& s) {
  return (s.kind == SourceSpec::Kind::kSynthetic && s.argument == "city_forward") || is_head_driven(s);
}

}  // namespace argus::camera
