// JSON -> CDR (argus topic pub): the bytes are the generated code's, for every type of the
// contract a zero sample round-trips, and a value that does not fit names its path.
#include <gtest/gtest.h>

#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/surveillancePubSubTypes.h"
#include "common/core/error.hpp"
#include "common/idl/cdr_encode.hpp"
#include "common/idl/cdr_json.hpp"
#include "tests/support/cdr.hpp"

namespace argus::idl {
namespace {

class CdrEncodeTest : public ::testing::Test {
 protected:
  void SetUp() override { reg_.load_folder(ARGUS_IDL_DIR); }
  const Type& type(const std::string& name) {
    const TypePtr t = reg_.find(name);
    if (!t) throw std::runtime_error("no type " + name);
    return *t;
  }
  std::string error_of(const std::string& name, const std::string& text) {
    try {
      (void)json_to_cdr(type(name), parse_sample_text(text));
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  TypeRegistry reg_;
};

TEST_F(CdrEncodeTest, TheBytesAreTheGeneratedCodesForAnImageAndATrackList) {
  msg::Image im;
  im.header().stamp_ns(-5);
  im.header().seq(42);
  im.header().frame_id("cam");
  im.width_px(3);
  im.height_px(1);
  im.encoding("rgb8");
  im.step_bytes(9);
  im.data() = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  const auto image_bytes = test::serialize_sample<msg::ImagePubSubType>(im);
  JsonOptions full;
  full.max_bytes_inline = 0;
  const auto image_json = cdr_to_json(type("argus::msg::Image"), image_bytes, full);
  EXPECT_EQ(json_to_cdr(type("argus::msg::Image"), image_json), image_bytes);

  msg::TrackList tl;
  tl.header().stamp_ns(123456789);
  tl.frame_index(7);
  tl.confirmed(1);
  msg::Track t;
  t.id(3);
  t.state(msg::TRACK_CONFIRMED);
  t.box_px().x_px(1.5);
  t.ground_m().y(-2.25);
  t.has_ground(true);
  t.hits(9);
  tl.tracks().push_back(t);
  const auto track_bytes = test::serialize_sample<msg::TrackListPubSubType>(tl);
  EXPECT_EQ(json_to_cdr(type("argus::msg::TrackList"), cdr_to_json(type("argus::msg::TrackList"), track_bytes)),
            track_bytes);
  // Typed by a person: YAML flow, fields left out, the enum by name.
  const auto typed = json_to_cdr(type("argus::msg::TrackList"),
                                 parse_sample_text("{header: {stamp_ns: 123456789}, frame_index: 7, confirmed: 1, "
                                                   "tracks: [{id: 3, state: TRACK_CONFIRMED, box_px: {x_px: 1.5}, "
                                                   "ground_m: {y: -2.25}, has_ground: true, hits: 9}]}"));
  EXPECT_EQ(typed, track_bytes);
}

TEST_F(CdrEncodeTest, EveryTypeOfTheContractRoundTripsFromItsZeroSample) {
  size_t structs = 0;
  for (const auto& name : reg_.names()) {
    const Type& t = type(name);
    if (t.kind != Kind::kStruct) continue;
    ++structs;
    const auto zero = json_to_cdr(t, nlohmann::ordered_json::object());
    const auto decoded = cdr_to_json(t, zero);
    EXPECT_EQ(json_to_cdr(t, decoded), zero) << name;
    EXPECT_EQ(cdr_to_json(t, json_to_cdr(t, decoded)), decoded) << name;
  }
  EXPECT_GT(structs, 20u);
}

TEST_F(CdrEncodeTest, AValueThatDoesNotFitNamesItsPath) {
  EXPECT_NE(error_of("argus::msg::TrackList", "{tracks: [{}, {state: TRACK_GONE}]}")
                .find("tracks[1].state: \"TRACK_GONE\" is not an enumerator of argus::msg::TrackState"),
            std::string::npos);
  EXPECT_NE(error_of("argus::msg::TrackList", R"({"frame_indx": 1})")
                .find("frame_indx: argus::msg::TrackList has no field 'frame_indx' (fields: header, frame_index"),
            std::string::npos)
      << error_of("argus::msg::TrackList", R"({"frame_indx": 1})");
  EXPECT_NE(error_of("argus::msg::Image", R"({"width_px": -1})").find("width_px: -1 does not fit unsigned long"),
            std::string::npos);
  EXPECT_NE(error_of("argus::msg::Image", R"({"width_px": 1.5})").find("expected a whole number"), std::string::npos);
  EXPECT_NE(error_of("argus::msg::Image", R"({"encoding": "0123456789abcdefg"})").find("exceeds its bound 16"),
            std::string::npos);
  EXPECT_NE(error_of("argus::msg::CameraInfo", R"({"distortion": [1, 2]})")
                .find("distortion: expected an array of 5, got 2 elements"),
            std::string::npos);
  EXPECT_NE(error_of("argus::msg::Image", "{width_px: [1, 2").find("neither JSON nor YAML"), std::string::npos);
  EXPECT_NE(error_of("argus::msg::Image", R"({"header": 5})").find("header: expected an object"), std::string::npos);
}

TEST_F(CdrEncodeTest, QuotedYamlScalarsStayStrings) {
  const auto j = parse_sample_text("{frame_id: '42', seq: 42, flag: true, name: abc, x: -1.5}");
  EXPECT_TRUE(j["frame_id"].is_string());
  EXPECT_TRUE(j["seq"].is_number_unsigned());
  EXPECT_TRUE(j["flag"].is_boolean());
  EXPECT_EQ(j["name"], "abc");
  EXPECT_EQ(j["x"], -1.5);
}

}  // namespace
}  // namespace argus::idl
