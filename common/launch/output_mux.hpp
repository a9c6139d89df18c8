#pragma once
// Children's stdout/stderr: each line goes to the terminal prefixed with the process name
// (coloured on a terminal) and, unprefixed, into the process' log file in the run folder.

#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace argus::launch {

class OutputMux {
 public:
  /// `colour`: ANSI colours for the prefixes (when stdout is a terminal). `echo` false: nothing
  /// goes to the terminal, the lines only into the log files (a tool that runs many scenarios).
  explicit OutputMux(bool colour, bool echo = true);
  ~OutputMux();
  OutputMux(const OutputMux&) = delete;
  OutputMux& operator=(const OutputMux&) = delete;

  /// Starts forwarding the read end `fd` of a child's pipe; takes ownership of `fd`.
  /// `log_fd` (not owned) receives the raw lines.
  void add(int fd, const std::string& name, int log_fd);
  /// A line of the launcher itself, "[launch] ..." style.
  void say(const std::string& line);
  /// Forwards what is still buffered and stops when every pipe is closed or after `ms`.
  void drain(int ms);

 private:
  struct Stream {
    int fd;
    std::string name;
    int log_fd;
    int colour;
    std::string partial;
  };
  void run();
  void emit(const Stream& s, const std::string& line);

  bool colour_;
  bool echo_;
  int next_colour_ = 0;
  std::mutex mutex_;
  std::vector<Stream> streams_;  // guarded by mutex_
  bool stop_ = false;            // guarded by mutex_
  std::thread thread_;
};

}  // namespace argus::launch
