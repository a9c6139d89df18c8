#include "common/app/shutdown.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstring>

#include "common/core/log.hpp"

namespace argus::app {
namespace {
sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}
}  // namespace

ShutdownSignal::ShutdownSignal() {
  // A reader gone away (a closed pipe) must not kill the service: write() reports EPIPE.
  ::signal(SIGPIPE, SIG_IGN);
  const sigset_t set = stop_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([this] { run(); });
}

ShutdownSignal::~ShutdownSignal() {
  closing_.store(true);
  pthread_kill(thread_.native_handle(), SIGTERM);  // wakes sigwait()
  thread_.join();
}

void ShutdownSignal::request() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    requested_.store(true);
  }
  cv_.notify_all();
}

bool ShutdownSignal::wait_until(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_until(lock, deadline, [this] { return requested_.load(); });
}

void ShutdownSignal::run() {
  const sigset_t set = stop_signals();
  for (;;) {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) continue;
    if (closing_.load()) return;
    if (requested_.load() && signal_.load() != 0) {
      // Second signal: the user does not want to wait for a clean stop.
      static constexpr char kMsg[] = "second stop signal: exiting now\n";
      (void)!::write(STDERR_FILENO, kMsg, sizeof kMsg - 1);
      _exit(128 + sig);
    }
    signal_.store(sig);
    ARGUS_INFO("received " << strsignal(sig) << ", stopping");
    request();
  }
}

SignalEvent::SignalEvent(int signal_number) : signal_(signal_number) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, signal_);
  // The thread is born with every asynchronous signal blocked (it takes only its own, with
  // sigwait): a SIGTERM arriving before a ShutdownSignal blocks it elsewhere must not reach
  // this thread, whose default action would end the process.
  sigset_t all, before;
  sigfillset(&all);
  for (const int sync : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTRAP, SIGABRT}) sigdelset(&all, sync);
  pthread_sigmask(SIG_BLOCK, &all, &before);
  thread_ = std::thread([this, set] {
    for (;;) {
      int sig = 0;
      if (sigwait(&set, &sig) != 0) continue;
      if (closing_.load()) return;
      count_.fetch_add(1);
    }
  });
  // The calling thread keeps its mask, plus this signal (for the threads it starts later).
  sigaddset(&before, signal_);
  pthread_sigmask(SIG_SETMASK, &before, nullptr);
}

SignalEvent::~SignalEvent() {
  closing_.store(true);
  pthread_kill(thread_.native_handle(), signal_);  // wakes sigwait()
  thread_.join();
}

}  // namespace argus::app
