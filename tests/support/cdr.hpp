#pragma once
// The CDR bytes (encapsulation header included) of a message, as a DataWriter would send them.

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace argus::test {

template <typename PubSubType>
std::vector<uint8_t> serialize_sample(typename PubSubType::type& message) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&message)());
  if (!type.serialize(&message, &payload)) throw std::runtime_error("serialization failed");
  return {payload.data, payload.data + payload.length};
}

}  // namespace argus::test
