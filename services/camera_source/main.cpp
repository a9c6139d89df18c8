// argus-camera: publishes camera images (Image + CameraInfo) from a video file, an image
// folder, a V4L2 device or a synthetic scene.

#include <filesystem>
#include <iostream>

#include "common/app/service_cli.hpp"
#include "common/app/shutdown.hpp"
#include "common/core/error.hpp"
#include "common/core/log.hpp"
#include "common/dds/participant.hpp"
#include "services/camera_source/node.hpp"

namespace {

// Consistency checks the generic range checks cannot express.
void check_config(const argus::config::CameraSourceConfig& cfg,
                  const argus::config::LoadedConfig& loaded) {
  const auto& out = cfg.output();
  loaded.check((out.width_px() == 0) == (out.height_px() == 0), "output.width_px",
               "set output.width_px and output.height_px together (or neither)");
  loaded.check(!cfg.image_topic().empty(), "image_topic", "must not be empty");
  loaded.check(argus::camera::camera_info_topic_for(cfg) != cfg.image_topic(), "camera_info_topic",
               "must differ from image_topic");
  loaded.check(cfg.intrinsics().distortion_size() <= 5, "intrinsics.distortion",
               "at most 5 coefficients (k1, k2, p1, p2, k3)");
  try {
    const auto spec = argus::camera::parse_source_spec(cfg.source());
    loaded.check(cfg.clock_head_state_topic().empty() ||
                     (spec.kind == argus::camera::SourceSpec::Kind::kSynthetic && spec.argument == "plaza_wide"),
                 "clock_head_state_topic", "only synthetic:plaza_wide can be paced by head states");
  } catch (const argus::Error& e) {
    loaded.check(false, "source", e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string binary = "argus-camera";
  argus::log::set_service_name(binary);
  argus::app::ServiceCli cli(binary,
                             "Publishes camera images (argus::msg::Image + CameraInfo) from a "
                             "video file, an image folder, a V4L2 device or a synthetic scene.");
  cli.add_config_option("--source", "source",
                        "video:PATH | folder:PATH | device:N | synthetic:moving_texture");
  cli.add_config_option("--rate", "rate_hz", "Frames per second, 0 = as fast as possible");
  cli.add_config_option("--frames", "max_frames", "Stop after N frames (0 = no limit)");
  cli.add_config_option("--topic", "image_topic", "Image topic (CameraInfo goes to its sibling camera_info)");
  cli.add_config_flag("--loop", "loop", "Start the video or folder again at its end");
  cli.add_config_option("--wait-subscribers", "wait_for_subscribers",
                        "Start publishing once N readers match the image topic");
  if (const auto code = cli.parse(argc, argv)) return *code;

  return argus::app::run_main(binary, [&] {
    argus::config::CameraSourceConfig cfg;
    argus::config::LoadedConfig loaded;
    if (cli.load(&cfg, &loaded)) return 0;
    check_config(cfg, loaded);
    if (!cfg.world_file().empty()) {
      loaded.check(!cfg.has_world(), "world_file", "set world or world_file, not both");
      std::filesystem::path file(cfg.world_file());
      if (file.is_relative() && !loaded.path().empty()) file = std::filesystem::path(loaded.path()).parent_path() / file;
      argus::config::LoadedConfig loaded_world;
      argus::config::load(file.string(), {}, cfg.mutable_world(), &loaded_world);
    }
    argus::log::set_service_name(cfg.name());
    const uint32_t domain = argus::dds::resolve_domain(cli.domain_flag(), cfg.dds().domain_id());

    argus::app::ShutdownSignal shutdown;  // before any DDS thread exists
    argus::camera::RunSummary summary;
    {
      argus::camera::CameraNode node(cfg, domain, shutdown);
      summary = node.run();
    }  // participant deleted here: its /dev/shm files go with it
    std::cout << argus::camera::format_summary(binary, summary) << std::endl;
    return 0;
  });
}
