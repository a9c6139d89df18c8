#pragma once
// A launch manifest (common/config/proto/launch.proto) turned into a checked plan: binaries
// resolved, config paths made absolute, dependencies known to exist and acyclic, processes in
// start order. Every problem is a usage error naming file, line and field.

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace argus::launch {

enum class ReadyRule { kStarted, kStatus, kFirstSample };

struct ProcessPlan {
  std::string name;
  std::string binary;  ///< absolute path
  std::vector<std::string> args;
  std::map<std::string, std::string> env;
  std::vector<std::string> after;
  ReadyRule ready = ReadyRule::kStatus;
  std::string ready_topic;  ///< kFirstSample
  std::chrono::milliseconds ready_timeout{15000};
  bool restart_on_failure = false;
  int max_restarts = 0;
  std::chrono::milliseconds backoff{500};
  bool required = true;
  bool ends_run = false;
};

struct LaunchPlan {
  std::string name;
  std::string manifest_path;
  uint32_t domain_id = 0;
  std::string run_root;
  std::chrono::milliseconds grace{3000};
  std::vector<ProcessPlan> processes;  ///< in start order (dependencies first)
  /// DDS Security keystore (absolute), empty when off; identities checked to exist.
  std::string keystore;
  /// Other hosts of a secure deployment (the manifest's `peers`, checked); empty: this host only
  /// (or ARGUS_DDS_PEERS, which every process reads itself).
  std::vector<std::string> peers;
};

/// Identity of the launcher's own participants in a keystore.
inline constexpr const char* kLauncherIdentity = "launch";

struct LaunchOverrides {
  std::optional<uint32_t> domain;     ///< --domain
  std::string record_file;            ///< --record FILE: adds the recorder
  std::string run_root;               ///< --run-root DIR
  std::vector<std::string> sets;      ///< --set field=value on the manifest
  /// --arg NAME=ARGUMENT: appended to the arguments of process NAME, in order (e.g.
  /// "nav=--goal-name=wide_straight" picks a goal without editing the scenario).
  std::vector<std::string> process_args;
  std::string keystore;               ///< --keystore DIR (beats the manifest)
};

/// Loads and checks `manifest_path`. Throws argus::Error(kUsage).
[[nodiscard]] LaunchPlan load_plan(const std::string& manifest_path,
                                   const LaunchOverrides& overrides);

}  // namespace argus::launch
