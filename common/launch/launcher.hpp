#pragma once
// `argus launch`: starts the processes of a plan in order, waits for each one's readiness,
// forwards their output, restarts them per policy, and stops them all in reverse order.
//
// Exit code of run(): 0 when stopped by a signal or when the process that ends the run exited
// 0; that process' own code when it failed, and a required process' own code when it exited
// without a restart left (128 + signal when killed); 1 (with the process and reason logged)
// when a process was not ready in time or could not be started.

#include <string>

#include "common/app/shutdown.hpp"
#include "common/launch/manifest.hpp"

namespace argus::launch {

struct LauncherOptions {
  bool colour = false;   ///< ANSI colours on the output prefixes
  bool status_line = false;  ///< a live status line while waiting (terminals)
  /// false: the processes' and the launcher's lines go only into the run folder's logs, not to
  /// stdout (`argus experiment` runs many scenarios and prints one line per run).
  bool echo = true;
};

class Launcher {
 public:
  Launcher(LaunchPlan plan, LauncherOptions options);
  /// Runs the scenario until it ends or `shutdown` is requested. The run folder is created
  /// under plan.run_root; it holds one log file per process and launch.log.
  int run(app::ShutdownSignal& shutdown);
  /// The run folder (valid after run() started).
  [[nodiscard]] const std::string& run_dir() const { return run_dir_; }

 private:
  LaunchPlan plan_;
  LauncherOptions options_;
  std::string run_dir_;
};

}  // namespace argus::launch
