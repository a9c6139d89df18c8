#pragma once
// For tests that stand in for a service's peers over DDS (a node fed input by the test): the
// test's participant, and the service's status as it reports its counters.

#include <chrono>
#include <optional>
#include <string>

#include "argus/msg/systemPubSubTypes.h"
#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"

namespace argus::test {

/// Options of a participant of the test on `domain` with the argus default profile.
[[nodiscard]] dds::ParticipantOptions stand_in_options(uint32_t domain, const std::string& name = "stand_in");

/// The first status of `service` on `statuses` (a reader of system/status) that reports at
/// least `input_errors` rejected inputs, within `timeout`; nullopt if none did.
[[nodiscard]] std::optional<msg::ServiceStatus> status_with_input_errors(
    dds::Reader<msg::ServiceStatusPubSubType>& statuses, const std::string& service, uint64_t input_errors,
    std::chrono::milliseconds timeout = std::chrono::seconds(10));

}  // namespace argus::test
