#include "common/launch/output_mux.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iterator>

namespace argus::launch {
namespace {
void write_all(int fd, const std::string& s) {
  const char* p = s.data();
  size_t left = s.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w <= 0) return;
    p += w;
    left -= static_cast<size_t>(w);
  }
}
constexpr int kColours[] = {36, 33, 35, 32, 34, 96, 93, 95, 92, 94};
}  // namespace

OutputMux::OutputMux(bool colour, bool echo) : colour_(colour), echo_(echo) { thread_ = std::thread([this] { run(); }); }

OutputMux::~OutputMux() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  thread_.join();
  for (auto& s : streams_) ::close(s.fd);
}

void OutputMux::add(int fd, const std::string& name, int log_fd) {
  std::lock_guard<std::mutex> lock(mutex_);
  int colour = kColours[next_colour_++ % static_cast<int>(std::size(kColours))];
  for (const auto& s : streams_) {
    if (s.name == name) colour = s.colour;  // a restarted process keeps its colour
  }
  streams_.push_back({fd, name, log_fd, colour, {}});
}

void OutputMux::emit(const Stream& s, const std::string& line) {
  std::string out;
  if (colour_) {
    out = "\033[" + std::to_string(s.colour) + "m" + s.name + " |\033[0m " + line + "\n";
  } else {
    out = s.name + " | " + line + "\n";
  }
  if (echo_) write_all(STDOUT_FILENO, out);
  if (s.log_fd >= 0) write_all(s.log_fd, line + "\n");
}

void OutputMux::say(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (echo_) write_all(STDOUT_FILENO, (colour_ ? "\033[1m[launch]\033[0m " : "[launch] ") + line + "\n");
}

void OutputMux::drain(int ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (streams_.empty()) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void OutputMux::run() {
  char buf[65536];
  for (;;) {
    std::vector<pollfd> fds;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) return;
      for (const auto& s : streams_) fds.push_back({s.fd, POLLIN, 0});
    }
    if (fds.empty()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    if (::poll(fds.data(), fds.size(), 50) <= 0) continue;
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& pfd : fds) {
      if ((pfd.revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      auto it = std::find_if(streams_.begin(), streams_.end(),
                             [&](const Stream& s) { return s.fd == pfd.fd; });
      if (it == streams_.end()) continue;
      const ssize_t n = ::read(pfd.fd, buf, sizeof buf);
      if (n > 0) {
        it->partial.append(buf, static_cast<size_t>(n));
        size_t start = 0, nl = 0;
        while ((nl = it->partial.find('\n', start)) != std::string::npos) {
          emit(*it, it->partial.substr(start, nl - start));
          start = nl + 1;
        }
        it->partial.erase(0, start);
      } else {
        // EOF: the child closed its end (exited).
        if (!it->partial.empty()) emit(*it, it->partial);
        ::close(it->fd);
        streams_.erase(it);
      }
    }
  }
}

}  // namespace argus::launch
