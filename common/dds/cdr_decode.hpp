#pragma once
// A typed message from its recorded CDR bytes (encapsulation header included): what a DataReader
// would have delivered. For tools that read recordings (`argus report`).

#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <cstdint>
#include <span>

namespace argus::dds {

/// False (out unspecified) when the bytes are not a valid sample of the type.
template <typename PubSubType>
bool decode_cdr(std::span<const uint8_t> bytes, typename PubSubType::type& out) {
  if (bytes.size() < 4) return false;
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<uint32_t>(bytes.size());
  try {
    return type.deserialize(&payload, &out);
  } catch (...) {  // Fast CDR throws on truncated input
    return false;
  }
}

}  // namespace argus::dds
