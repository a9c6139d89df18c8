// CDR serialization of the IDL types: what the recorder stores and replay republishes must
// survive a deserialize/serialize round trip byte for byte.

#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <vector>

#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/systemPubSubTypes.h"
#include "common/dds/raw_type.hpp"
#include "common/dds/test/test_messages.hpp"
#include "tests/support/cdr.hpp"

namespace argus::dds {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <typename PubSubType>
std::vector<uint8_t> serialize(PubSubType&, typename PubSubType::type& message) {
  return argus::test::serialize_sample<PubSubType>(message);
}

TEST(Cdr, ImageRoundTripIsByteIdentical) {
  msg::ImagePubSubType type;
  msg::Image original = test::make_image(64, 48, 5);
  const std::vector<uint8_t> bytes = serialize(type, original);
  ASSERT_GT(bytes.size(), original.data().size());
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[1], 0x01);  // CDR little endian encapsulation

  SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<uint32_t>(bytes.size());
  msg::Image decoded;
  ASSERT_TRUE(type.deserialize(&payload, &decoded));
  EXPECT_EQ(decoded, original);
  EXPECT_EQ(serialize(type, decoded), bytes);
}

TEST(Cdr, RawTypeCopiesPayloadVerbatim) {
  msg::ServiceStatusPubSubType typed;
  msg::ServiceStatus status;
  status.service("svc");
  status.state(msg::SERVICE_RUNNING);
  status.messages_out(42);
  const std::vector<uint8_t> bytes = serialize(typed, status);

  RawPubSubType raw("argus::msg::ServiceStatus");
  EXPECT_STREQ(raw.getName(), "argus::msg::ServiceStatus");
  RawSample sample{bytes};
  SerializedPayload_t payload(raw.getSerializedSizeProvider(&sample)());
  ASSERT_TRUE(raw.serialize(&sample, &payload));
  EXPECT_EQ(std::vector<uint8_t>(payload.data, payload.data + payload.length), bytes);

  RawSample back;
  ASSERT_TRUE(raw.deserialize(&payload, &back));
  EXPECT_EQ(back.bytes, bytes);
  msg::ServiceStatus decoded;
  ASSERT_TRUE(typed.deserialize(&payload, &decoded));
  EXPECT_EQ(decoded, status);
}

TEST(Cdr, RawTypeRejectsPayloadWithoutEncapsulation) {
  RawPubSubType raw("x");
  RawSample tiny{{0x00, 0x01}};
  SerializedPayload_t payload(16);
  EXPECT_FALSE(raw.serialize(&tiny, &payload));
}

TEST(Cdr, BoundedTypesAreBoundedForDataSharing) {
  // Data-sharing needs bounded types; an unbounded member would silently disable it.
  EXPECT_TRUE(msg::ImagePubSubType().is_bounded());
  EXPECT_TRUE(msg::CameraInfoPubSubType().is_bounded());
  EXPECT_TRUE(msg::StereoFramePubSubType().is_bounded());
  // (fastddsgen 2.3 calls a struct with an enum member unbounded: ServiceStatus is, and it
  // does not need data-sharing.)
  // A full-HD BGR frame fits.
  EXPECT_GE(msg::ImagePubSubType().m_typeSize, 1920u * 1080u * 3u);
}

}  // namespace
}  // namespace argus::dds
