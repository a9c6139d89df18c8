// Raw (type-agnostic) readers and writers over real DDS between two participants: the bytes a
// recorder takes are the bytes the typed writer serialized, and what a raw writer publishes
// typed readers receive unchanged.

#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <atomic>
#include <thread>

#include "argus/msg/sensorPubSubTypes.h"
#include "common/core/error.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/raw_type.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/test/test_messages.hpp"
#include "tests/support/cdr.hpp"
#include "tests/support/domain.hpp"
#include "tests/support/process.hpp"

namespace argus::dds {
namespace {

using namespace std::chrono_literals;

std::vector<uint8_t> serialize(msg::Image& m) {
  return argus::test::serialize_sample<msg::ImagePubSubType>(m);
}

ParticipantOptions options(uint32_t domain, const std::string& name) {
  ParticipantOptions o;
  o.domain_id = domain;
  o.profiles_file = std::string(ARGUS_SOURCE_DIR) + "/deploy/profiles/argus_default.xml";
  o.name = name;
  return o;
}

class RawRoundTrip : public ::testing::Test {
 protected:
  argus::test::DomainLease lease_;
  uint32_t domain_ = lease_.id();
  std::string topic_ = argus::test::unique_name("raw_roundtrip");
};

TEST_F(RawRoundTrip, TypedWriterToRawReaderGivesSerializedBytes) {
  Participant pub(options(domain_, "pub"));
  Participant sub(options(domain_, "sub"));
  Writer<msg::ImagePubSubType> writer(pub, topic_, qos::kLossless);
  RawReader reader(sub, topic_, argus::type_names::kImage, qos::kLossless);
  ASSERT_TRUE(writer.wait_for_matched(1, 5s));
  ASSERT_TRUE(reader.wait_for_matched(1, 5s));

  std::vector<std::vector<uint8_t>> expected;
  for (uint64_t i = 0; i < 5; ++i) {
    msg::Image m = test::make_image(320, 240, i);
    expected.push_back(serialize(m));
    ASSERT_TRUE(writer.write(m));
  }
  for (uint64_t i = 0; i < 5; ++i) {
    RawSample sample;
    SampleMeta meta;
    ASSERT_TRUE(reader.take(sample, &meta, 5s)) << "sample " << i;
    EXPECT_EQ(sample.bytes, expected[i]) << "sample " << i;
    EXPECT_EQ(meta.writer_sequence, i + 1);  // DDS sequence numbers start at 1
  }
  EXPECT_EQ(reader.dropped(), 0u);
}

TEST_F(RawRoundTrip, RawWriterToTypedReaderGivesTheOriginalMessage) {
  Participant pub(options(domain_, "pub"));
  Participant sub(options(domain_, "sub"));
  Participant recorder(options(domain_, "recorder"));
  RawWriter writer(pub, topic_, argus::type_names::kImage, qos::kLossless);
  Reader<msg::ImagePubSubType> typed(sub, topic_, qos::kLossless);
  RawReader raw(recorder, topic_, argus::type_names::kImage, qos::kLossless);
  ASSERT_TRUE(writer.wait_for_matched(2, 5s));

  msg::Image original = test::make_image(768, 576, 9);  // 1.3 MB: fragmented on the wire
  RawSample sample{serialize(original)};
  ASSERT_TRUE(writer.write(sample));

  msg::Image received;
  ASSERT_TRUE(typed.take(received, nullptr, 5s));
  EXPECT_EQ(received, original);
  RawSample again;
  ASSERT_TRUE(raw.take(again, nullptr, 5s));
  EXPECT_EQ(again.bytes, sample.bytes);
}

TEST_F(RawRoundTrip, ReaderQueueDropsOldestAndCountsIt) {
  Participant pub(options(domain_, "pub"));
  Participant sub(options(domain_, "sub"));
  Writer<msg::ImagePubSubType> writer(pub, topic_, qos::kLossless);
  ReaderOptions ro;
  ro.queue_capacity = 2;
  Reader<msg::ImagePubSubType> reader(sub, topic_, qos::kLossless, ro);
  ASSERT_TRUE(writer.wait_for_matched(1, 5s));
  for (uint64_t i = 0; i < 5; ++i) ASSERT_TRUE(writer.write(test::make_image(8, 8, i)));
  ASSERT_TRUE(argus::test::eventually([&] { return reader.received() >= 5; }, 5s));
  msg::Image m;
  ASSERT_TRUE(reader.take(m, nullptr, 1s));
  EXPECT_EQ(m.header().seq(), 3u);  // 0, 1, 2 dropped: the two newest are kept
  ASSERT_TRUE(reader.take(m, nullptr, 1s));
  EXPECT_EQ(m.header().seq(), 4u);
  EXPECT_EQ(reader.dropped(), 3u);
  EXPECT_FALSE(reader.take(m));
}

// The listener may run while a reader is being built or torn down: a transient-local stream
// delivers its history at once, and in one process Fast DDS calls the listener on the writing
// thread. RawReader derives from Reader, so during its construction and destruction the
// object's vtable pointer changes; the listener must not go through it (TSan found that race
// in the launcher's first-sample readers). Under TSan this test shows the race; in every build
// each reader of the twenty must get samples while the writer keeps publishing.
TEST_F(RawRoundTrip, ReadersMadeAndDroppedWhileAStreamFlowsEachTakeSamples) {
  Participant pub(options(domain_, "pub"));
  Participant sub(options(domain_, "sub"));
  Writer<msg::ImagePubSubType> writer(pub, topic_, qos::kImageStream);
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    for (uint64_t i = 0; !stop.load(); ++i) {
      (void)writer.write(test::make_image(16, 16, i));
      std::this_thread::sleep_for(1ms);
    }
  });
  int with_samples = 0;
  for (int r = 0; r < 20; ++r) {
    RawReader reader(sub, topic_, argus::type_names::kImage, qos::kImageStream);
    if (argus::test::eventually([&] { return reader.received() >= 3; }, 5s)) ++with_samples;
    RawSample sample;
    EXPECT_TRUE(reader.take(sample)) << "reader " << r;
    EXPECT_FALSE(sample.bytes.empty()) << "reader " << r;
  }
  stop = true;
  publisher.join();
  EXPECT_EQ(with_samples, 20);
}

TEST_F(RawRoundTrip, RawAndTypedEndpointsOfOneTypeNeedSeparateParticipants) {
  Participant p(options(domain_, "p"));
  Reader<msg::ImagePubSubType> typed(p, topic_, qos::kLossless);
  EXPECT_THROW(RawReader(p, topic_, argus::type_names::kImage, qos::kLossless), Error);
}

}  // namespace
}  // namespace argus::dds
