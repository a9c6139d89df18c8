#include "services/camera_source/sources/source_spec.hpp"

#include "common/core/error.hpp"
#include "services/camera_source/sources/device_source.hpp"
#include "services/camera_source/sources/folder_source.hpp"
#include "services/camera_source/sources/synthetic_source.hpp"
#include "services/camera_source/sources/video_source.hpp"
#include "services/camera_source/sources/world_source.hpp"

namespace argus::camera {

SourceSpec parse_source_spec(const std::string& text) {
  static constexpr const char* kForms =
      "expected video:PATH, folder:PATH, device:N or synthetic:NAME";
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon + 1 >= text.size()) {
    throw usage_error("source '" + text + "': " + kForms);
  }
  const std::string kind = text.substr(0, colon);
  SourceSpec spec;
  spec.argument = text.substr(colon + 1);
  if (kind == "video") {
    spec.kind = SourceSpec::Kind::kVideo;
  } else if (kind == "folder") {
    spec.kind = SourceSpec::Kind::kFolder;
  } else if (kind == "device") {
    spec.kind = SourceSpec::Kind::kDevice;
    if (spec.argument.find_first_not_of("0123456789") != std::string::npos) {
      throw usage_error("source '" + text + "': the device is a V4L2 index, e.g. device:0");
    }
  } else if (kind == "synthetic") {
    spec.kind = SourceSpec::Kind::kSynthetic;
  } else {
    throw usage_error("source '" + text + "': unknown kind '" + kind + "', " + kForms);
  }
  return spec;
}

std::unique_ptr<FrameSource> open_source(const SourceSpec& spec, const SourceParams& params) {
  switch (spec.kind) {
    case SourceSpec::Kind::kVideo:
      return std::make_unique<VideoSource>(spec.argument, params.max_consecutive_failures);
    case SourceSpec::Kind::kFolder:
      return std::make_unique<FolderSource>(spec.argument);
    case SourceSpec::Kind::kDevice:
      return std::make_unique<DeviceSource>(std::stoi(spec.argument));
    case SourceSpec::Kind::kSynthetic:
      if (spec.argument == "moving_texture") {
        return std::make_unique<SyntheticSource>(params.moving_texture);
      }
      if (spec.argument == "plaza_wide") {
        return std::make_unique<FixedWorldSource>(params.world_view, params.rate_hz, spec.argument);
      }
      if (spec.argument == "city_forward" || spec.argument == "stereo_head") {
        throw usage_error("synthetic:" + spec.argument + " renders one frame per vehicle or head state: it is not "
                          "a frame source (the camera node drives it)");
      }
      break;
  }
  std::string known;
  for (const char* s : kSyntheticScenes) known += std::string(known.empty() ? "" : ", ") + s;
  throw usage_error("unknown synthetic scene '" + spec.argument + "'; known: " + known);
}

}  // namespace argus::camera
