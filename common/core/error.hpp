#pragma once
// The one error type of argus, and the process exit codes every binary keeps to.

#include <stdexcept>
#include <string>

namespace argus {

/// Exit codes shared by every argus binary (README, "Command-line conventions").
enum class ExitCode : int {
  kOk = 0,       ///< done
  kRuntime = 1,  ///< runtime failure (DDS entity could not be created, device lost, ...)
  kUsage = 2,    ///< bad usage or bad config: the message names file, line and field
};

/// An error a service reports and exits with. `code` says which exit code it maps to.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& what) : std::runtime_error(what), code_(code) {}
  [[nodiscard]] ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

/// Bad usage or config (exit 2).
inline Error usage_error(const std::string& what) { return {ExitCode::kUsage, what}; }
/// Runtime failure (exit 1).
inline Error runtime_error(const std::string& what) { return {ExitCode::kRuntime, what}; }

}  // namespace argus
