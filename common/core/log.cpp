#include "common/core/log.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <ctime>
#include <mutex>

namespace argus::log {
namespace {

std::atomic<int> g_level{static_cast<int>(Level::kInfo)};
std::mutex g_name_mutex;
std::string g_name = "argus";  // guarded by g_name_mutex

const char* level_tag(Level level) {
  switch (level) {
    case Level::kDebug: return "D";
    case Level::kInfo: return "I";
    case Level::kWarn: return "W";
    case Level::kError: return "E";
    case Level::kOff: break;
  }
  return "?";
}

}  // namespace

void set_service_name(std::string_view name) {
  std::lock_guard<std::mutex> lock(g_name_mutex);
  g_name = std::string(name);
}

void set_level(Level lvl) { g_level.store(static_cast<int>(lvl)); }

Level level() { return static_cast<Level>(g_level.load()); }

bool parse_level(std::string_view text, Level* out) {
  struct Entry { std::string_view name; Level level; };
  static constexpr Entry kLevels[] = {{"debug", Level::kDebug}, {"info", Level::kInfo},
                                      {"warn", Level::kWarn},   {"error", Level::kError},
                                      {"off", Level::kOff}};
  for (const auto& e : kLevels) {
    if (e.name == text) {
      *out = e.level;
      return true;
    }
  }
  return false;
}

void init_from_env() {
  const char* env = std::getenv("ARGUS_LOG_LEVEL");
  Level lvl{};
  if (env != nullptr && parse_level(env, &lvl)) set_level(lvl);
}

void write(Level lvl, std::string_view message) {
  // Wall-clock time of day with milliseconds: for people reading logs, not for data.
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  tm tm_utc{};
  gmtime_r(&ts.tv_sec, &tm_utc);
  char stamp[32];
  const size_t n = strftime(stamp, sizeof stamp, "%H:%M:%S", &tm_utc);
  std::string line;
  line.reserve(message.size() + 64);
  line.append(stamp, n);
  char ms[16];
  snprintf(ms, sizeof ms, ".%03ld", ts.tv_nsec / 1000000L);
  line.append(ms);
  line.append(" ");
  line.append(level_tag(lvl));
  line.append(" [");
  {
    std::lock_guard<std::mutex> lock(g_name_mutex);
    line.append(g_name);
  }
  line.append("] ");
  line.append(message);
  line.push_back('\n');
  const char* p = line.data();
  size_t left = line.size();
  while (left > 0) {
    const ssize_t w = ::write(STDERR_FILENO, p, left);
    if (w <= 0) break;  // nowhere to report a failing stderr
    p += w;
    left -= static_cast<size_t>(w);
  }
}

}  // namespace argus::log
