#include "common/dds/raw_type.hpp"

#include <cstring>

namespace argus::dds {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

RawPubSubType::RawPubSubType(const std::string& type_name) {
  setName(type_name.c_str());
  // Only a first guess for pre-allocated pools: the profiles used with raw types reallocate.
  m_typeSize = 4096;
  m_isGetKeyDefined = false;
}

bool RawPubSubType::serialize(void* data, SerializedPayload_t* payload) {
  const auto* sample = static_cast<const RawSample*>(data);
  const auto size = static_cast<uint32_t>(sample->bytes.size());
  if (size < 4 || size > payload->max_size) return false;
  std::memcpy(payload->data, sample->bytes.data(), size);
  payload->length = size;
  // Representation identifier: 00 01 = CDR little endian, 00 00 = big endian.
  payload->encapsulation = sample->bytes[1] == 0x01 ? CDR_LE : CDR_BE;
  return true;
}

bool RawPubSubType::deserialize(SerializedPayload_t* payload, void* data) {
  auto* sample = static_cast<RawSample*>(data);
  sample->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawPubSubType::getSerializedSizeProvider(void* data) {
  const auto* sample = static_cast<const RawSample*>(data);
  return [sample] { return static_cast<uint32_t>(sample->bytes.size()); };
}

void* RawPubSubType::createData() { return new RawSample(); }

void RawPubSubType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawPubSubType::getKey(void*, InstanceHandle_t*, bool) { return false; }

fdds::TypeSupport make_raw_type(const std::string& type_name) {
  return fdds::TypeSupport(new RawPubSubType(type_name));
}

}  // namespace argus::dds
