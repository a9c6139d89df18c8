#include "common/app/service_cli.hpp"

#include <iostream>

#include "common/core/error.hpp"
#include "common/core/log.hpp"

namespace argus::app {

const char* version() { return ARGUS_VERSION_STRING; }

ServiceCli::ServiceCli(std::string binary, std::string summary)
    : binary_(std::move(binary)), app_(std::move(summary), binary_) {
  app_.set_version_flag("--version", std::string(binary_) + " " + version());
  app_.add_option("--config", config_path_, "Config file (protobuf text format)")
      ->check(CLI::ExistingFile);
  app_.add_option("--set", sets_, "Set one config field: field.path=value (repeatable)")
      ->type_name("FIELD=VALUE");
  app_.add_option("--domain", domain_, "DDS domain id (overrides ARGUS_DOMAIN and the config)")
      ->check(CLI::Range(0, 232));
  app_.add_flag("--print-config", print_config_, "Print the effective config and exit");
  app_.add_option("--log-level", log_level_, "Log level: debug, info, warn, error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error", "off"}));
  app_.footer(
      "Exit codes: 0 done, 1 runtime failure, 2 bad usage or config.\n"
      "Environment: ARGUS_DOMAIN (DDS domain), ARGUS_DDS_PROFILES (XML profile file),\n"
      "ARGUS_DDS_PARTICIPANT (participant profile in it, e.g. argus_participant_udp),\n"
      "ARGUS_SECURITY_KEYSTORE (DDS Security keystore, deploy/security/make_keystore.sh),\n"
      "ARGUS_SECURITY_IDENTITY (identity in it; default the service name),\n"
      "ARGUS_LOG_LEVEL (debug|info|warn|error).");
}

void ServiceCli::add_config_option(const std::string& flag, const std::string& field,
                                   const std::string& help) {
  auto s = std::make_unique<Shortcut>();
  s->field = field;
  s->option = app_.add_option(flag, s->value, help + " (config: " + field + ")");
  shortcuts_.push_back(std::move(s));
}

void ServiceCli::add_config_flag(const std::string& flag, const std::string& field,
                                 const std::string& help) {
  auto s = std::make_unique<Shortcut>();
  s->field = field;
  s->is_flag = true;
  s->option = app_.add_flag(flag, s->flag_value, help + " (config: " + field + "=true)");
  shortcuts_.push_back(std::move(s));
}

std::optional<int> ServiceCli::parse(int argc, char** argv) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app_.exit(e);  // prints help/version to stdout, errors to stderr
    return code == 0 ? 0 : static_cast<int>(ExitCode::kUsage);
  }
  log::init_from_env();
  if (!log_level_.empty()) {
    log::Level lvl{};
    if (log::parse_level(log_level_, &lvl)) log::set_level(lvl);
  }
  return std::nullopt;
}

bool ServiceCli::load(google::protobuf::Message* config, config::LoadedConfig* loaded) {
  std::vector<std::string> overrides;
  for (const auto& s : shortcuts_) {
    if (s->option->count() == 0) continue;
    overrides.push_back(s->field + "=" + (s->is_flag ? std::string("true") : s->value));
  }
  overrides.insert(overrides.end(), sets_.begin(), sets_.end());
  config::load(config_path_, overrides, config, loaded);
  if (print_config_) {
    std::cout << config::to_text_with_defaults(*config);
    return true;
  }
  return false;
}

dds::ParticipantOptions participant_options(const config::DdsConfig& dds, uint32_t domain_id,
                                            const std::string& name,
                                            eprosima::fastdds::dds::DomainParticipantListener* listener) {
  dds::ParticipantOptions o;
  o.domain_id = domain_id;
  o.profiles_file = dds.profiles_file();
  o.participant_profile = dds.participant_profile();
  o.security_keystore = dds.security_keystore();
  o.name = name;
  o.listener = listener;
  return o;
}

int run_main(const std::string& binary, const std::function<int()>& body) {
  try {
    return body();
  } catch (const Error& e) {
    ARGUS_ERROR(e.what());
    if (e.code() == ExitCode::kUsage) {
      ARGUS_ERROR("see " << binary << " --help");
    }
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    ARGUS_ERROR("unexpected failure: " << e.what());
    return static_cast<int>(ExitCode::kRuntime);
  }
}

}  // namespace argus::app
