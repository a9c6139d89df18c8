#pragma once
// Child processes for multi-process tests: start a binary with arguments and environment,
// capture its stdout and stderr into files, wait with a timeout, signal, and always reap it
// (the destructor kills what is still running, so no test leaves orphans).

#include <sys/types.h>

#include <chrono>
#include <map>
#include <optional>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "common/launch/shm_files.hpp"

namespace argus::test {

using launch::mapped_shm_files;

class Process {
 public:
  /// Starts `binary` (a path) with `args`; `env` entries are added to this process'
  /// environment. Output goes to temp files read by out() / err().
  Process(const std::string& binary, const std::vector<std::string>& args,
          const std::map<std::string, std::string>& env = {});
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  [[nodiscard]] pid_t pid() const { return pid_; }
  /// Waits for the exit; the exit code (128 + signal if killed by one), nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  [[nodiscard]] bool running();
  void signal(int sig);
  /// Writes `text` to the process' stdin (a pipe kept open until close_stdin() or the end).
  void write_stdin(const std::string& text);
  void close_stdin();
  /// Everything the process wrote so far.
  [[nodiscard]] std::string out() const;
  [[nodiscard]] std::string err() const;

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::string out_path_, err_path_;
  int stdin_fd_ = -1;  // write end of the child's stdin
};

/// Instrumented builds (deploy/sanitize.sh) run every process several times slower (a lockstep
/// mission under ASan, Debug: ~300 s instead of ~40 s); waits for a scenario to end scale by
/// this. Waits that measure promptness (a crash noticed within 1.5 s) do not.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr int kSanitizerSlowdown = 3;
#else
inline constexpr int kSanitizerSlowdown = 1;
#endif

/// Path of an argus binary in the build tree ("argus-camera").
[[nodiscard]] std::string binary_path(const std::string& name);

/// Polls `condition` every 20 ms until it holds or `timeout` passes.
bool eventually(const std::function<bool()>& condition, std::chrono::milliseconds timeout);

}  // namespace argus::test
