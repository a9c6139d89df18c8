#pragma once
// A type-agnostic DDS type: samples are the serialized CDR bytes (encapsulation header
// included), copied verbatim, under a type name chosen at run time. The recorder takes
// samples of any type with it and replay publishes them again; typed readers receive them
// byte-identical. Keyless types only.

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "common/dds/reader.hpp"
#include "common/dds/writer.hpp"

namespace argus::dds {

struct RawSample {
  /// The serialized payload: 4-byte encapsulation header (00 01 = CDR little endian) + body.
  std::vector<uint8_t> bytes;
};

class RawPubSubType : public fdds::TopicDataType {
 public:
  using type = RawSample;

  explicit RawPubSubType(const std::string& type_name);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5) override;
};

/// Type support of a raw type named `type_name` (e.g. "argus::msg::Image").
[[nodiscard]] fdds::TypeSupport make_raw_type(const std::string& type_name);

/// Writes RawSample bytes under `type_name` on `topic`.
class RawWriter : public Writer<RawPubSubType> {
 public:
  RawWriter(Participant& participant, const std::string& topic, const std::string& type_name,
            const std::string& profile)
      : Writer<RawPubSubType>(participant, topic, make_raw_type(type_name), profile) {}
};

/// Takes the serialized bytes of any type named `type_name` on `topic`.
class RawReader : public Reader<RawPubSubType> {
 public:
  RawReader(Participant& participant, const std::string& topic, const std::string& type_name,
            const std::string& profile, ReaderOptions options = {})
      : Reader<RawPubSubType>(participant, topic, make_raw_type(type_name), profile, options) {}
};

}  // namespace argus::dds
