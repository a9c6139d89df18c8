// Writes the seed corpus of the CDR and MCAP harnesses into OUT_DIR/<harness>/: default
// messages of every IDL type (and a few filled ones) as CDR, and tiny recordings made by the
// project's MCAP writer (no compression, zstd, lz4, a torn one). The config corpus is copies
// of deploy/*.pbtxt (deploy/fuzz.sh). Built only with ARGUS_FUZZ.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "argus/msg/gazePubSubTypes.h"
#include "argus/msg/geometryPubSubTypes.h"
#include "argus/msg/headPubSubTypes.h"
#include "argus/msg/headerPubSubTypes.h"
#include "argus/msg/navigationPubSubTypes.h"
#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/surveillancePubSubTypes.h"
#include "argus/msg/systemPubSubTypes.h"
#include "argus/msg/truthPubSubTypes.h"
#include "argus/msg/vehiclePubSubTypes.h"
#include "common/idl/idl_types.hpp"
#include "common/record/mcap_writer.hpp"
#include "tests/support/cdr.hpp"

namespace fs = std::filesystem;
using namespace argus;

namespace {

void write(const fs::path& p, const std::vector<uint8_t>& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

std::vector<uint8_t> with_selector(uint8_t selector, const std::vector<uint8_t>& body) {
  std::vector<uint8_t> out{selector};
  out.insert(out.end(), body.begin(), body.end());
  return out;
}

msg::Image small_image() {
  msg::Image m;
  m.header().stamp_ns(123);
  m.header().seq(7);
  m.header().frame_id("cam");
  m.width_px(2);
  m.height_px(2);
  m.encoding("mono8");
  m.step_bytes(2);
  m.data() = {1, 2, 3, 4};
  return m;
}

msg::TrackList two_tracks() {
  msg::TrackList m;
  m.header().frame_id("wide");
  m.tracks().resize(2);
  m.tracks()[0].id(1);
  m.tracks()[1].id(2);
  return m;
}

void cdr_corpus(const fs::path& dir) {
  fs::create_directories(dir);
  uint8_t index = 0;
#define ARGUS_FUZZ_TYPE(T)                                                              \
  {                                                                                     \
    msg::T m;                                                                           \
    write(dir / ("default_" #T), with_selector(index, test::serialize_sample<msg::T##PubSubType>(m)));     \
    ++index;                                                                            \
  }
#include "tests/fuzz/cdr_types.inc"
#undef ARGUS_FUZZ_TYPE
  auto image = small_image();
  write(dir / "image_2x2", with_selector(4, test::serialize_sample<msg::ImagePubSubType>(image)));
  auto tracks = two_tracks();
  write(dir / "tracklist_2", with_selector(25, test::serialize_sample<msg::TrackListPubSubType>(tracks)));
}

void mcap_file(const fs::path& p, record::Compression compression, const idl::TypeRegistry& reg) {
  record::WriterOptions o;
  o.profile = "ros2";  // any profile; argus writes its own
  o.compression = compression;
  o.chunk_size = 256;
  record::McapWriter w(p.string(), o);
  const std::string idl_text = reg.schema_text("argus::msg::Image");
  const uint16_t s = w.add_schema("argus::msg::Image", "omgidl",
                                  {reinterpret_cast<const uint8_t*>(idl_text.data()), idl_text.size()});
  const uint16_t c = w.add_channel(s, "camera/image", "cdr", {{"dds_type", "argus::msg::Image"}});
  const std::string clock_text = reg.schema_text("argus::msg::Clock");
  const uint16_t s2 = w.add_schema("argus::msg::Clock", "omgidl",
                                   {reinterpret_cast<const uint8_t*>(clock_text.data()), clock_text.size()});
  const uint16_t c2 = w.add_channel(s2, "clock", "cdr", {});
  auto image = small_image();
  const auto bytes = test::serialize_sample<msg::ImagePubSubType>(image);
  msg::Clock clock;
  for (uint32_t i = 0; i < 3; ++i) {
    clock.stamp_ns(1000 * i);
    const auto cb = test::serialize_sample<msg::ClockPubSubType>(clock);
    w.write(c, i, 1000 * i, 1000 * i, bytes);
    w.write(c2, i, 1000 * i + 1, 1000 * i + 1, cb);
  }
  w.add_metadata("argus.recorder", {{"lost.camera/image", "0"}, {"lost.clock", "2"}});
  w.close();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_make_corpus OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  cdr_corpus(out / "cdr_decode_fuzz");
  idl::TypeRegistry reg;
  reg.load_folder(ARGUS_FUZZ_IDL_DIR);
  const fs::path mdir = out / "mcap_reader_fuzz";
  fs::create_directories(mdir);
  mcap_file(mdir / "none.mcap", record::Compression::kNone, reg);
  mcap_file(mdir / "zstd.mcap", record::Compression::kZstd, reg);
  mcap_file(mdir / "lz4.mcap", record::Compression::kLz4, reg);
  // A torn file: the writer killed in the middle of the data section.
  const auto size = fs::file_size(mdir / "zstd.mcap");
  fs::copy_file(mdir / "zstd.mcap", mdir / "torn.mcap", fs::copy_options::overwrite_existing);
  fs::resize_file(mdir / "torn.mcap", size * 2 / 3);
  std::cout << "corpus written to " << out << "\n";
  return 0;
}
