// libFuzzer harness: the first byte picks a service config message, the rest is protobuf text
// format given to the one config loader (common/config/loader.hpp):
//   - parse_text, then to_text / to_text_with_defaults, which must parse back to the same;
//   - load() from a scratch file, with the generic checks (NaN, declared min/max), and
//     --set overrides taken from comment lines "#set a.b=value" of the text itself;
//   - LoadedConfig::locate for every field set and for paths from "#loc a.b[2]" lines.
// Usage errors (argus::Error) are the expected answer to bad text; crashes and UB are bugs.

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <array>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "binocular_tracker.pb.h"
#include "camera_source.pb.h"
#include "image_probe.pb.h"
#include "kinematics.pb.h"
#include "launch.pb.h"
#include "recorder.pb.h"
#include "replay.pb.h"
#include "surveillance_tracker.pb.h"
#include "uav_navigator.pb.h"
#include "vehicle_dynamics.pb.h"
#include "world.pb.h"
#include "common/config/loader.hpp"
#include "common/core/error.hpp"
#include "tests/fuzz/harness.hpp"

namespace argus::fuzz {
namespace {

namespace gp = google::protobuf;

const std::array<const gp::Message*, 12> kMessages = {
    &config::CameraSourceConfig::default_instance(),
    &config::VehicleDynamicsConfig::default_instance(),
    &config::BinocularTrackerConfig::default_instance(),
    &config::SurveillanceTrackerConfig::default_instance(),
    &config::LaunchManifest::default_instance(),
    &config::UavNavigatorConfig::default_instance(),
    &config::RecorderConfig::default_instance(),
    &config::ReplayConfig::default_instance(),
    &config::WorldConfig::default_instance(),
    &config::ImageProbeConfig::default_instance(),
    &config::StereoHeadConfig::default_instance(),
    &config::TolerancePlansConfig::default_instance(),
};

// Dotted paths of every field set in `m` ("a.b[1].c"), at most `budget` of them.
void set_paths(const gp::Message& m, const std::string& prefix, std::vector<std::string>* out,
               int depth) {
  if (depth > 8 || out->size() > 200) return;
  std::vector<const gp::FieldDescriptor*> fields;
  m.GetReflection()->ListFields(m, &fields);
  for (const auto* f : fields) {
    const std::string name = prefix.empty() ? f->name() : prefix + "." + f->name();
    if (!f->is_repeated()) {
      out->push_back(name);
      if (f->cpp_type() == gp::FieldDescriptor::CPPTYPE_MESSAGE) {
        set_paths(m.GetReflection()->GetMessage(m, f), name, out, depth + 1);
      }
      continue;
    }
    const int n = m.GetReflection()->FieldSize(m, f);
    for (int i = 0; i < n && i < 4; ++i) {
      const std::string item = name + "[" + std::to_string(i) + "]";
      out->push_back(item);
      if (f->cpp_type() == gp::FieldDescriptor::CPPTYPE_MESSAGE) {
        set_paths(m.GetReflection()->GetRepeatedMessage(m, f, i), item, out, depth + 1);
      }
    }
  }
}

// Lines "#<key> rest" of the text (comments for the parser).
std::vector<std::string> directives(const std::string& text, const std::string& key) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line) && out.size() < 16) {
    if (line.rfind(key, 0) == 0) out.push_back(line.substr(key.size()));
  }
  return out;
}

}  // namespace

int config_loader(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const gp::Message& proto = *kMessages[data[0] % kMessages.size()];
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);

  // parse_text and the text round trip.
  std::unique_ptr<gp::Message> msg(proto.New());
  bool parsed = false;
  try {
    config::parse_text(text, "fuzz.pbtxt", msg.get());
    parsed = true;
  } catch (const Error&) {
  }
  if (parsed) {
    const std::string once = config::to_text(*msg);
    std::unique_ptr<gp::Message> back(proto.New());
    try {
      config::parse_text(once, "to_text", back.get());
    } catch (const Error& e) {
      fail(std::string("to_text does not parse back: ") + e.what());
    }
    if (config::to_text(*back) != once) fail("to_text does not round-trip");
    const std::string full = config::to_text_with_defaults(*msg);
    std::unique_ptr<gp::Message> with_defaults(proto.New());
    try {
      config::parse_text(full, "to_text_with_defaults", with_defaults.get());
    } catch (const Error& e) {
      fail(std::string("to_text_with_defaults does not parse back: ") + e.what());
    }
  }

  // load(): file, overrides, generic checks, then locating fields.
  const std::string path = scratch_path("config.pbtxt");
  write_file(path, data + 1, size - 1);
  struct Cleanup {
    std::string p;
    ~Cleanup() { std::remove(p.c_str()); }
  } cleanup{path};
  std::unique_ptr<gp::Message> loaded_msg(proto.New());
  config::LoadedConfig loaded;
  bool ok = false;
  try {
    config::load(path, directives(text, "#set "), loaded_msg.get(), &loaded);
    ok = true;
  } catch (const Error&) {
  }
  std::vector<std::string> paths = directives(text, "#loc ");
  if (ok) set_paths(*loaded_msg, "", &paths, 0);
  for (const auto& p : paths) {
    (void)loaded.locate(p);
    try {
      loaded.check(false, p, "fuzz");
      fail("check(false) did not throw");
    } catch (const Error&) {
    }
  }
  return 0;
}

}  // namespace argus::fuzz

ARGUS_FUZZ_TARGET(argus::fuzz::config_loader)
