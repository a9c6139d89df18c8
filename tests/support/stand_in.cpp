#include "tests/support/stand_in.hpp"

namespace argus::test {

dds::ParticipantOptions stand_in_options(uint32_t domain, const std::string& name) {
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.profiles_file = std::string(ARGUS_SOURCE_DIR) + "/deploy/profiles/argus_default.xml";
  o.name = name;
  return o;
}

std::optional<msg::ServiceStatus> status_with_input_errors(dds::Reader<msg::ServiceStatusPubSubType>& statuses,
                                                           const std::string& service, uint64_t input_errors,
                                                           std::chrono::milliseconds timeout) {
  msg::ServiceStatus st;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (statuses.take(st, nullptr, std::chrono::milliseconds(100)) && st.service() == service &&
        st.input_errors() >= input_errors) {
      return st;
    }
  }
  return std::nullopt;
}

}  // namespace argus::test
