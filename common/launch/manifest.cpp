#include "common/launch/manifest.hpp"

#include <algorithm>

#include <unistd.h>

#include <filesystem>
#include <set>

#include "common/config/loader.hpp"
#include "common/core/error.hpp"
#include "common/core/install_paths.hpp"
#include "common/core/time.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/security.hpp"
#include "launch.pb.h"

namespace argus::launch {
namespace fs = std::filesystem;
using config::LaunchManifest;

namespace {

std::string resolve_binary(const std::string& binary) {
  if (binary.find('/') != std::string::npos) return fs::absolute(binary).lexically_normal().string();
  return (fs::path(paths::binary_dir()) / binary).string();
}

bool is_executable(const std::string& path) { return ::access(path.c_str(), X_OK) == 0; }

std::chrono::milliseconds ms(double seconds) {
  return std::chrono::milliseconds(time::s_to_ns(seconds) / time::kNsPerMs);
}

// Dependencies first, otherwise manifest order; a cycle is a usage error.
std::vector<ProcessPlan> start_order(std::vector<ProcessPlan> in, const config::LoadedConfig& cfg) {
  std::vector<ProcessPlan> out;
  std::set<std::string> placed;
  while (!in.empty()) {
    bool progress = false;
    for (auto it = in.begin(); it != in.end();) {
      const bool deps_placed = std::all_of(it->after.begin(), it->after.end(),
                                           [&](const std::string& d) { return placed.count(d) > 0; });
      if (deps_placed) {
        placed.insert(it->name);
        out.push_back(std::move(*it));
        it = in.erase(it);
        progress = true;
      } else {
        ++it;
      }
    }
    if (!progress) {
      std::string names;
      for (const auto& p : in) names += (names.empty() ? "" : ", ") + p.name;
      cfg.check(false, "process", "the 'after' dependencies of " + names + " form a cycle");
    }
  }
  return out;
}

}  // namespace

LaunchPlan load_plan(const std::string& manifest_path, const LaunchOverrides& overrides) {
  LaunchManifest m;
  config::LoadedConfig cfg;
  config::load(manifest_path, overrides.sets, &m, &cfg);
  const fs::path base = fs::absolute(manifest_path).parent_path();

  LaunchPlan plan;
  plan.name = m.name();
  plan.manifest_path = fs::absolute(manifest_path).string();
  plan.domain_id = dds::resolve_domain(overrides.domain, m.domain_id());
  plan.run_root = overrides.run_root.empty() ? m.run_root() : overrides.run_root;
  plan.grace = ms(m.grace_period_s());
  cfg.check(m.process_size() > 0, "process", "the manifest starts no process");

  std::set<std::string> names;
  int ends_run = 0;
  for (int i = 0; i < m.process_size(); ++i) {
    const auto& p = m.process(i);
    const std::string field = "process[" + std::to_string(i) + "]";
    cfg.check(!p.name().empty(), field + ".name", "every process needs a name");
    cfg.check(p.name().find_first_of("/ \t") == std::string::npos, field + ".name",
              "'" + p.name() + "': no slashes or spaces (it names the log file)");
    cfg.check(names.insert(p.name()).second, field + ".name", "'" + p.name() + "' is used twice");
    cfg.check(!p.binary().empty(), field + ".binary", "process '" + p.name() + "' has no binary");
    ProcessPlan pp;
    pp.name = p.name();
    pp.binary = resolve_binary(p.binary());
    cfg.check(is_executable(pp.binary), field + ".binary",
              "'" + pp.binary + "' is not an executable (is it built?)");
    if (!p.config().empty()) {
      const fs::path c = fs::path(p.config()).is_absolute() ? fs::path(p.config()) : base / p.config();
      cfg.check(fs::is_regular_file(c), field + ".config", "config file '" + c.string() + "' not found");
      pp.args = {"--config", c.lexically_normal().string()};
    }
    if (p.set_name()) {
      pp.args.push_back("--set");
      pp.args.push_back("name=" + p.name());
    }
    pp.args.insert(pp.args.end(), p.args().begin(), p.args().end());
    for (const auto& e : p.env()) {
      cfg.check(!e.name().empty(), field + ".env", "an env entry without a name");
      pp.env[e.name()] = e.value();
    }
    pp.after.assign(p.after().begin(), p.after().end());
    switch (p.ready().rule_case()) {
      case LaunchManifest::Readiness::kFirstSampleTopic:
        pp.ready = ReadyRule::kFirstSample;
        pp.ready_topic = p.ready().first_sample_topic();
        cfg.check(!pp.ready_topic.empty(), field + ".ready.first_sample_topic", "empty topic");
        break;
      case LaunchManifest::Readiness::kStarted:
        pp.ready = ReadyRule::kStarted;
        break;
      default:
        pp.ready = ReadyRule::kStatus;
        break;
    }
    pp.ready_timeout = ms(p.ready().timeout_s());
    pp.restart_on_failure = p.restart().policy() == LaunchManifest::Restart::ON_FAILURE;
    pp.max_restarts = static_cast<int>(p.restart().max_restarts());
    pp.backoff = ms(p.restart().backoff_s());
    pp.required = p.required();
    pp.ends_run = p.ends_run();
    if (pp.ends_run) ++ends_run;
    cfg.check(ends_run <= 1, field + ".ends_run", "only one process can end the run");
    plan.processes.push_back(std::move(pp));
  }
  for (int i = 0; i < m.process_size(); ++i) {
    for (int k = 0; k < m.process(i).after_size(); ++k) {
      const std::string& dep = m.process(i).after(k);
      cfg.check(names.count(dep) > 0, "process[" + std::to_string(i) + "].after",
                "'" + dep + "' is not a process of this manifest");
      cfg.check(dep != m.process(i).name(), "process[" + std::to_string(i) + "].after",
                "a process cannot wait for itself");
    }
  }
  for (const std::string& a : overrides.process_args) {
    const auto eq = a.find('=');
    const std::string name = eq == std::string::npos ? std::string() : a.substr(0, eq);
    auto it = std::find_if(plan.processes.begin(), plan.processes.end(), [&](const ProcessPlan& p) { return p.name == name; });
    if (eq == std::string::npos || it == plan.processes.end()) {
      std::string known;
      for (const auto& p : plan.processes) known += (known.empty() ? "" : ", ") + p.name;
      throw usage_error("--arg '" + a + "': expected PROCESS=ARGUMENT with PROCESS one of " + known);
    }
    it->args.push_back(a.substr(eq + 1));
  }
  if (!overrides.record_file.empty()) {
    ProcessPlan rec;
    rec.name = "recorder";
    rec.binary = resolve_binary("argus-record");
    if (!is_executable(rec.binary)) {
      throw usage_error("--record: the recorder '" + rec.binary +
                        "' is not built in this version of argus");
    }
    cfg.check(names.count("recorder") == 0, "process", "--record adds 'recorder', which exists");
    rec.args = {"-o", fs::absolute(overrides.record_file).string()};
    rec.ready = ReadyRule::kStatus;
    rec.required = true;
    // Recorder first, so it sees every topic from its first sample.
    plan.processes.insert(plan.processes.begin(), std::move(rec));
    for (auto& p : plan.processes) {
      if (p.name != "recorder") p.after.push_back("recorder");
    }
  }
  plan.processes = start_order(std::move(plan.processes), cfg);

  // Security: every process needs its identity (and the launcher its own) before anything
  // starts; a missing one is named here with the command that makes it.
  std::optional<std::string> keystore = dds::resolve_keystore(overrides.keystore);
  if (overrides.keystore.empty() && !m.keystore().empty()) {
    keystore = fs::path(m.keystore()).is_absolute() ? m.keystore() : (base / m.keystore()).string();
  }
  if (keystore) {
    plan.keystore = fs::absolute(*keystore).lexically_normal().string();
    const std::string make = std::string(dds::kMakeKeystoreScript) + " " + plan.keystore;
    cfg.check(fs::is_directory(plan.keystore), "keystore",
              "keystore '" + plan.keystore + "' is not a folder: make it with " + make);
    std::string missing;
    if (!fs::is_directory(dds::identity_dir(plan.keystore, kLauncherIdentity))) missing += std::string(" ") + kLauncherIdentity;
    for (const auto& p : plan.processes) {
      if (!fs::is_directory(dds::identity_dir(plan.keystore, p.name))) missing += " " + p.name;
    }
    cfg.check(missing.empty(), "keystore",
              "keystore '" + plan.keystore + "' lacks the identities" + missing + ": add them with " + make + missing);
  }
  if (m.peers_size() > 0) {
    cfg.check(keystore.has_value(), "peers", "peers name the other hosts of a secure deployment: set a keystore too");
    for (int i = 0; i < m.peers_size(); ++i) {
      try {
        (void)dds::resolve_secure_peers({m.peers(i)});  // a wrong entry named here, before anything starts
      } catch (const Error& e) {
        cfg.check(false, "peers[" + std::to_string(i) + "]", e.what());
      }
    }
    plan.peers.assign(m.peers().begin(), m.peers().end());
  }
  return plan;
}

}  // namespace argus::launch
