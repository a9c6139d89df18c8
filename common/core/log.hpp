#pragma once
// The one logger of argus: levels, a service-name prefix, one line per record on stderr.
//
//   ARGUS_INFO("published " << n << " frames");
//
// A record is formatted into a local buffer and written with a single write(2), so lines of
// concurrent threads and of processes sharing a terminal never interleave.

#include <sstream>
#include <string>
#include <string_view>

namespace argus::log {

enum class Level : int { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3, kOff = 4 };

/// Sets the name that prefixes every line (the service instance name). Call once in main().
void set_service_name(std::string_view name);
/// Records below `level` are discarded. Default kInfo; ARGUS_LOG_LEVEL=debug|info|warn|error|off
/// in the environment sets it at start-up (see init_from_env()).
void set_level(Level level);
[[nodiscard]] Level level();
/// Parses "debug", "info", "warn", "error", "off"; returns false on anything else.
[[nodiscard]] bool parse_level(std::string_view text, Level* out);
/// Applies ARGUS_LOG_LEVEL if set and valid.
void init_from_env();

/// Writes one record (a newline is appended).
void write(Level level, std::string_view message);

/// Collects one record through operator<< and writes it when destroyed.
class Record {
 public:
  explicit Record(Level level) : level_(level) {}
  Record(const Record&) = delete;
  Record& operator=(const Record&) = delete;
  ~Record() { write(level_, stream_.str()); }
  template <typename T>
  Record& operator<<(const T& value) {
    stream_ << value;
    return *this;
  }

 private:
  Level level_;
  std::ostringstream stream_;
};

}  // namespace argus::log

#define ARGUS_LOG(lvl, expr)                                             \
  do {                                                                   \
    if (static_cast<int>(lvl) >= static_cast<int>(::argus::log::level())) { \
      ::argus::log::Record argus_log_record_(lvl);                       \
      argus_log_record_ << expr;                                         \
    }                                                                    \
  } while (false)

#define ARGUS_DEBUG(expr) ARGUS_LOG(::argus::log::Level::kDebug, expr)
#define ARGUS_INFO(expr) ARGUS_LOG(::argus::log::Level::kInfo, expr)
#define ARGUS_WARN(expr) ARGUS_LOG(::argus::log::Level::kWarn, expr)
#define ARGUS_ERROR(expr) ARGUS_LOG(::argus::log::Level::kError, expr)
