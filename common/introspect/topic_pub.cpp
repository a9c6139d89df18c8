// argus topic pub: a sample of any IDL type from its field values.
#include <thread>

#include "common/core/install_paths.hpp"
#include "common/dds/raw_type.hpp"
#include "common/idl/cdr_encode.hpp"
#include "common/introspect/observer.hpp"
#include "common/introspect/topic_tools.hpp"

namespace argus::introspect {
using namespace std::chrono_literals;

int pub_topic(const PubOptions& o, app::ShutdownSignal& shutdown, std::ostream& out) {
  if (o.rate_hz <= 0) throw usage_error("--rate must be > 0 Hz");
  // The text is checked before anything joins the domain: a typo fails at once.
  const nlohmann::ordered_json value = idl::parse_sample_text(o.sample);
  idl::TypeRegistry registry;
  registry.load_folder(paths::idl_dir());
  Observer obs(o.domain, "argus-topic-pub");
  const std::string type_name = o.type.empty() ? wait_for_type(obs, o.topic, o.wait_s, /*readers_too=*/true) : o.type;
  const idl::TypePtr type = registry.find(type_name);
  if (!type || type->kind != idl::Kind::kStruct) {
    throw usage_error("type " + type_name + " is not a struct of the IDL in " + paths::idl_dir() +
                      (o.type.empty() ? " (it is the type discovery reports for '" + o.topic + "')" : ""));
  }
  dds::RawSample sample{idl::json_to_cdr(*type, value)};
  dds::RawWriter writer(obs.participant, o.topic, type_name, qos::kReplay);
  const int readers = o.wait_matched >= 0 ? o.wait_matched : (o.once ? 1 : 0);
  if (readers > 0 && !writer.wait_for_matched(readers, ms(o.wait_s))) {
    throw runtime_error(std::to_string(writer.matched()) + " of " + std::to_string(readers) + " reader(s) of '" +
                        o.topic + "' matched within " + std::to_string(static_cast<int>(o.wait_s)) +
                        " s (see `argus topic info " + o.topic + " -v` for why a reader does not match)");
  }
  const uint64_t count = o.once ? 1 : o.count;
  const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(1.0 / o.rate_hz));
  auto next = std::chrono::steady_clock::now();
  uint64_t sent = 0;
  out << "publishing on '" << o.topic << "' (" << type_name << ", " << sample.bytes.size() << " bytes) to "
      << writer.matched() << " reader(s)\n" << std::flush;
  while (!shutdown.requested()) {
    if (!writer.write(sample)) throw runtime_error("writing a sample of '" + o.topic + "' failed");
    ++sent;
    out << "published #" << sent << "\n" << std::flush;
    if (count > 0 && sent >= count) break;
    next += period;
    const auto left = next - std::chrono::steady_clock::now();
    if (left > 0ns && shutdown.wait_for(left)) break;
  }
  // Reliable readers have the samples before the writer goes.
  if (writer.matched() > 0 && !writer.wait_for_acknowledgments(5s)) {
    out << "note: not every reader acknowledged within 5 s\n";
  }
  return 0;
}

}  // namespace argus::introspect
