// libFuzzer harness: the first byte picks one IDL type of idl/*.idl, the rest are its CDR
// bytes (encapsulation header included), decoded
//   - by the generated code through dds::decode_cdr<PubSubType> (what `argus report` uses);
//   - by the generic decoder idl::cdr_to_json driven by the IDL text (topic echo, bag export).
// Either may refuse the bytes; neither may crash. What the generated code accepts must
// serialise again, decode again to the same bytes, and decode by the generic decoder too.

#include <fastdds/rtps/common/SerializedPayload.h>

#include <optional>
#include <span>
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
#include "common/core/error.hpp"
#include "common/dds/cdr_decode.hpp"
#include "common/idl/cdr_json.hpp"
#include "common/idl/idl_types.hpp"
#include "tests/fuzz/harness.hpp"

#ifndef ARGUS_FUZZ_IDL_DIR
#error "ARGUS_FUZZ_IDL_DIR must name the folder of the .idl files"
#endif

namespace argus::fuzz {
namespace {

const idl::TypeRegistry& registry() {
  static const idl::TypeRegistry reg = [] {
    idl::TypeRegistry r;
    r.load_folder(ARGUS_FUZZ_IDL_DIR);
    return r;
  }();
  return reg;
}

// Serialises `m` as a DataWriter would; nullopt when the generated code refuses.
template <typename PubSubType>
std::optional<std::vector<uint8_t>> serialize(typename PubSubType::type& m) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  try {
    if (!type.serialize(&m, &payload)) return std::nullopt;
  } catch (...) {
    return std::nullopt;
  }
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

bool generic_decodes(const idl::Type& type, std::span<const uint8_t> bytes) {
  try {
    (void)idl::cdr_to_json(type, bytes).dump();
    (void)idl::cdr_to_json(type, bytes, idl::JsonOptions{0}).dump();
    return true;
  } catch (const Error&) {
    return false;
  }
}

template <typename PubSubType>
void decode(const char* scoped_name, std::span<const uint8_t> bytes) {
  const idl::TypePtr type = registry().find(scoped_name);
  if (type == nullptr) fail(std::string("no IDL type ") + scoped_name);
  (void)generic_decodes(*type, bytes);

  typename PubSubType::type m;
  if (!dds::decode_cdr<PubSubType>(bytes, m)) return;
  const auto again = serialize<PubSubType>(m);
  if (!again) return;  // e.g. a sequence longer than its bound: refused on the way out
  typename PubSubType::type m2;
  if (!dds::decode_cdr<PubSubType>(*again, m2)) fail(std::string(scoped_name) + ": own bytes do not decode");
  const auto third = serialize<PubSubType>(m2);
  if (!third || *third != *again) fail(std::string(scoped_name) + ": serialise/decode is not stable");
  if (!generic_decodes(*type, *again)) {
    fail(std::string(scoped_name) + ": the IDL decoder refuses what the generated code wrote");
  }
}

using Decoder = void (*)(std::span<const uint8_t>);
#define ARGUS_FUZZ_TYPE(T) \
  [](std::span<const uint8_t> b) { decode<msg::T##PubSubType>("argus::msg::" #T, b); },
constexpr Decoder kDecoders[] = {
#include "tests/fuzz/cdr_types.inc"
};
#undef ARGUS_FUZZ_TYPE
constexpr size_t kTypes = sizeof(kDecoders) / sizeof(kDecoders[0]);

}  // namespace

int cdr_decode(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  kDecoders[data[0] % kTypes](std::span<const uint8_t>(data + 1, size - 1));
  return 0;
}

}  // namespace argus::fuzz

ARGUS_FUZZ_TARGET(argus::fuzz::cdr_decode)
