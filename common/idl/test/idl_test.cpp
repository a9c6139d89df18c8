#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include "tests/support/cdr.hpp"
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/systemPubSubTypes.h"
#include "common/core/error.hpp"
#include "common/idl/cdr_json.hpp"

namespace argus::idl {
namespace {

template <typename PubSubType>
std::vector<uint8_t> serialize(typename PubSubType::type& m) {
  return argus::test::serialize_sample<PubSubType>(m);
}

class IdlTest : public ::testing::Test {
 protected:
  void SetUp() override { reg_.load_folder(ARGUS_IDL_DIR); }
  TypeRegistry reg_;
};

TEST_F(IdlTest, ParsesTheArgusContract) {
  const TypePtr image = reg_.find("argus::msg::Image");
  ASSERT_NE(image, nullptr);
  ASSERT_EQ(image->members.size(), 6u);
  EXPECT_EQ(image->members[0].name, "header");
  EXPECT_EQ(image->members[0].type->name, "argus::msg::Header");
  EXPECT_EQ(image->members[5].type->kind, Kind::kSequence);
  EXPECT_EQ(image->members[5].type->bound, 6220800u);
  const TypePtr info = reg_.find("argus::msg::CameraInfo");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->members[7].name, "distortion");
  EXPECT_EQ(info->members[7].array_dims, std::vector<uint32_t>{5});
  const TypePtr state = reg_.find("argus::msg::ServiceState");
  ASSERT_NE(state, nullptr);
  EXPECT_EQ(state->enumerators.front(), "SERVICE_STARTING");
}

TEST_F(IdlTest, DecodesAnImageLikeTheGeneratedCode) {
  msg::Image m;
  m.header().stamp_ns(-5);
  m.header().seq(42);
  m.header().frame_id("cam");
  m.width_px(4);
  m.height_px(2);
  m.encoding("mono8");
  m.step_bytes(4);
  m.data() = {1, 2, 3, 4, 5, 6, 7, 8};
  const auto bytes = serialize<msg::ImagePubSubType>(m);
  const auto j = cdr_to_json(*reg_.find("argus::msg::Image"), bytes);
  EXPECT_EQ(j["header"]["stamp_ns"], -5);
  EXPECT_EQ(j["header"]["seq"], 42);
  EXPECT_EQ(j["header"]["frame_id"], "cam");
  EXPECT_EQ(j["encoding"], "mono8");
  EXPECT_EQ(j["data"], nlohmann::ordered_json::array({1, 2, 3, 4, 5, 6, 7, 8}));
  // Large byte payloads are summarised, not listed.
  m.data().assign(1000, 7);
  const auto big = cdr_to_json(*reg_.find("argus::msg::Image"), serialize<msg::ImagePubSubType>(m));
  EXPECT_EQ(big["data"]["bytes"], 1000);
  EXPECT_EQ(big["data"]["fnv1a"].get<std::string>().size(), 16u);
}

TEST_F(IdlTest, DecodesDoublesArraysAndEnumsWithAlignment) {
  msg::CameraInfo info;
  info.width_px(640);
  info.fx_px(500.25);
  info.distortion({0.1, -0.2, 0.0, 0.0, 0.3});
  info.T_world_camera().position_m().z(10.0);
  info.T_world_camera().orientation().w(1.0);
  const auto j = cdr_to_json(*reg_.find("argus::msg::CameraInfo"),
                             serialize<msg::CameraInfoPubSubType>(info));
  EXPECT_EQ(j["width_px"], 640);
  EXPECT_DOUBLE_EQ(j["fx_px"].get<double>(), 500.25);
  EXPECT_DOUBLE_EQ(j["distortion"][4].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(j["T_world_camera"]["position_m"]["z"].get<double>(), 10.0);

  msg::ServiceStatus st;
  st.service("svc");
  st.state(msg::SERVICE_DEGRADED);
  st.messages_in(7);
  st.text("x");
  const auto s = cdr_to_json(*reg_.find("argus::msg::ServiceStatus"),
                             serialize<msg::ServiceStatusPubSubType>(st));
  EXPECT_EQ(s["state"], "SERVICE_DEGRADED");
  EXPECT_EQ(s["messages_in"], 7);
  EXPECT_EQ(s["text"], "x");
}

TEST_F(IdlTest, DecodesBigEndianCdr) {
  msg::Clock c;
  c.stamp_ns(123456789);
  c.rate(2.5);
  c.paused(true);
  char buf[64];
  eprosima::fastcdr::FastBuffer fb(buf, sizeof buf);
  eprosima::fastcdr::Cdr ser(fb, eprosima::fastcdr::Cdr::BIG_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  ser.serialize_encapsulation();
  c.serialize(ser);
  const std::vector<uint8_t> bytes(buf, buf + ser.getSerializedDataLength());
  EXPECT_EQ(bytes[1], 0x00);  // big endian
  const auto j = cdr_to_json(*reg_.find("argus::msg::Clock"), bytes);
  EXPECT_EQ(j["stamp_ns"], 123456789);
  EXPECT_DOUBLE_EQ(j["rate"].get<double>(), 2.5);
  EXPECT_EQ(j["paused"], true);
}

TEST_F(IdlTest, TruncatedOrBogusBytesAreAnErrorNotACrash) {
  msg::Image m;
  m.data().assign(100, 1);
  auto bytes = serialize<msg::ImagePubSubType>(m);
  const Type& image = *reg_.find("argus::msg::Image");
  for (size_t cut : {size_t{3}, size_t{10}, bytes.size() / 2, bytes.size() - 1}) {
    const std::vector<uint8_t> part(bytes.begin(), bytes.begin() + static_cast<long>(cut));
    EXPECT_THROW((void)cdr_to_json(image, part), Error) << "cut at " << cut;
  }
  // A sequence length beyond the bound (bit flip in the length field).
  auto bad = bytes;
  bad[bad.size() - 100 - 4 + 3] = 0x7f;
  EXPECT_THROW((void)cdr_to_json(image, bad), Error);
}

TEST_F(IdlTest, SchemaTextIsSelfContained) {
  const std::string text = reg_.schema_text("argus::msg::Image");
  EXPECT_EQ(text.find("#include"), std::string::npos);
  // Header (from header.idl) comes before Image, which uses it.
  EXPECT_LT(text.find("struct Header"), text.find("struct Image"));
  EXPECT_NE(text.find("struct Pose"), std::string::npos);
  // And it parses on its own.
  const auto path = std::filesystem::temp_directory_path() /
                    ("argus_schema_" + std::to_string(::getpid()) + ".idl");
  std::ofstream(path) << text;
  TypeRegistry alone;
  alone.load_file(path.string());
  EXPECT_NE(alone.find("argus::msg::Image"), nullptr);
  std::filesystem::remove(path);
}

TEST(IdlParser, SyntaxErrorNamesFileAndLine) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("argus_bad_" + std::to_string(::getpid()) + ".idl");
  std::ofstream(path) << "module m {\n  struct S {\n    long x\n  };\n};\n";
  TypeRegistry reg;
  try {
    reg.load_file(path.string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ":4: expected ';'"), std::string::npos)
        << e.what();
  }
  std::ofstream(path) << "struct S { Unknown u; };\n";
  EXPECT_THROW(TypeRegistry().load_file(path.string()), Error);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace argus::idl
