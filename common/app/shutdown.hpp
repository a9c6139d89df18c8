#pragma once
// SIGINT/SIGTERM as an ordinary event. The constructor blocks both signals in the calling
// thread, so create it first in main(), before any DDS participant: every thread started
// later (DDS ones included) inherits the mask, and a dedicated thread receives the signals
// with sigwait(). The service loop then stops cleanly and deletes its participant, which
// removes its /dev/shm files. A second signal while stopping exits at once.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace argus::app {

class ShutdownSignal {
 public:
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  [[nodiscard]] bool requested() const { return requested_.load(); }
  /// Asks the service to stop (end of input, fatal error); wakes every waiter.
  void request();
  /// Sleeps until `deadline`; returns true at once if a stop was (or gets) requested.
  bool wait_until(std::chrono::steady_clock::time_point deadline);
  bool wait_for(std::chrono::nanoseconds duration) {
    return wait_until(std::chrono::steady_clock::now() + duration);
  }
  /// The signal that asked for the stop, 0 if none did.
  [[nodiscard]] int signal_number() const { return signal_.load(); }

 private:
  void run();

  std::atomic<bool> requested_{false};
  std::atomic<bool> closing_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::thread thread_;
};

/// Another signal as an event (argus-record: SIGUSR1 asks for a snapshot). Like
/// ShutdownSignal it blocks the signal in the calling thread and takes it with sigwait() in a
/// thread of its own: create it in main() before any other thread (a ShutdownSignal's too),
/// or a thread without the mask takes the signal and its default action ends the process.
class SignalEvent {
 public:
  explicit SignalEvent(int signal_number);
  ~SignalEvent();
  SignalEvent(const SignalEvent&) = delete;
  SignalEvent& operator=(const SignalEvent&) = delete;
  /// Signals received since the last call (0 if none).
  [[nodiscard]] int take() { return count_.exchange(0); }

 private:
  int signal_;
  std::atomic<int> count_{0};
  std::atomic<bool> closing_{false};
  std::thread thread_;
};

}  // namespace argus::app
