// argus launch: the deployment tool (common/launch does the work).

#include <unistd.h>

#include "common/app/shutdown.hpp"
#include "common/launch/launcher.hpp"
#include "common/launch/manifest.hpp"
#include "services/argus/commands.hpp"

namespace argus::cli {

Command add_launch(CLI::App& app) {
  struct Options {
    std::string manifest;
    std::optional<uint32_t> domain;
    launch::LaunchOverrides overrides;
    bool check_only = false;
  };
  auto o = std::make_shared<Options>();
  app.add_option("manifest", o->manifest, "Launch manifest (deploy/<scenario>/launch.pbtxt)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--domain", o->domain, "DDS domain of every process (beats the manifest)")
      ->check(CLI::Range(0, 232));
  app.add_option("--record", o->overrides.record_file, "Also record every topic into FILE (MCAP)");
  app.add_option("--run-root", o->overrides.run_root, "Folder for the run folders (default: manifest's run_root)");
  app.add_option("--set", o->overrides.sets, "Set one manifest field: field.path=value (repeatable)");
  app.add_option("--arg", o->overrides.process_args,
                 "Append an argument to one process: PROCESS=ARGUMENT (repeatable), e.g. "
                 "nav=--goal-name=wide_straight");
  app.add_option("--keystore", o->overrides.keystore,
                 "DDS Security keystore (deploy/security/make_keystore.sh): authenticate, "
                 "check access and encrypt everything (beats the manifest's keystore)");
  app.add_flag("--check", o->check_only, "Check the manifest, print the start order and exit");
  app.footer(
      "Starts the processes in dependency order, waits for each one's readiness, prefixes their\n"
      "output with their names (logs in the run folder), restarts them per policy, and stops\n"
      "them in reverse order on SIGINT/SIGTERM or when the run ends.");
  return [o]() -> int {
    o->overrides.domain = o->domain;
    launch::LaunchPlan plan = launch::load_plan(o->manifest, o->overrides);
    if (o->check_only) {
      std::printf("manifest %s: %zu processes on domain %u%s, start order:\n", plan.manifest_path.c_str(),
                  plan.processes.size(), plan.domain_id,
                  plan.keystore.empty() ? "" : (", DDS Security with " + plan.keystore).c_str());
      for (const auto& p : plan.processes) std::printf("  %s  (%s)\n", p.name.c_str(), p.binary.c_str());
      return 0;
    }
    app::ShutdownSignal shutdown;
    launch::LauncherOptions lo;
    lo.colour = ::isatty(STDOUT_FILENO) != 0;
    lo.status_line = lo.colour;
    launch::Launcher launcher(std::move(plan), lo);
    return launcher.run(shutdown);
  };
}

}  // namespace argus::cli
