#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <thread>

#include "common/launch/child_process.hpp"

namespace argus::launch {
namespace {

SpawnSpec command(const std::string& binary, std::vector<std::string> args,
                  std::map<std::string, std::string> env = {}) {
  SpawnSpec s;
  s.binary = binary;
  s.args = std::move(args);
  s.env = std::move(env);
  return s;
}

using namespace std::chrono_literals;

TEST(ChildProcess, ExitCodesAndSignals) {
  const SpawnSpec ok = command("/bin/sh", {"-c", "exit 3"});
  EXPECT_EQ(wait_for_exit(spawn(ok), 5s), 3);
  const SpawnSpec missing = command("/nonexistent/binary", {});
  EXPECT_EQ(wait_for_exit(spawn(missing), 5s), 127);
  const SpawnSpec env = command("/bin/sh", {"-c", "test \"$ARGUS_X\" = yes"}, {{"ARGUS_X", "yes"}});
  EXPECT_EQ(wait_for_exit(spawn(env), 5s), 0);
}

TEST(ChildProcess, TerminateEscalatesToSigkill) {
  // A child that ignores SIGTERM is killed after the grace period.
  // `exec`: the sleep itself ignores SIGTERM (inherited) and dies with the SIGKILL; a forked one
  // would outlive the shell for 30 s and keep the test's output pipe open.
  const SpawnSpec stubborn = command("/bin/sh", {"-c", "trap '' TERM; exec sleep 30"});
  const pid_t pid = spawn(stubborn);
  // Wait until the shell has installed its trap: SIGTERM (bit 15) in its ignored set.
  const auto ignores_term = [pid] {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(status, line)) {
      if (line.rfind("SigIgn:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (SIGTERM - 1)) & 1u;
    }
    return 0ull;
  };
  for (int i = 0; i < 1000 && ignores_term() == 0; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_NE(ignores_term(), 0u) << "the shell never ignored SIGTERM";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(terminate(pid, 300ms), 128 + SIGKILL);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s);
  const SpawnSpec polite = command("/bin/sleep", {"30"});
  EXPECT_EQ(terminate(spawn(polite), 2s), 128 + SIGTERM);
}

TEST(ChildProcess, DescribesExits) {
  EXPECT_EQ(describe_exit(0), "exit code 0");
  EXPECT_EQ(describe_exit(128 + SIGKILL), "killed by SIGKILL");
  EXPECT_EQ(describe_exit(128 + SIGSEGV), "killed by SIGSEGV");
  EXPECT_NE(describe_exit(127).find("could not be started"), std::string::npos);
}

}  // namespace
}  // namespace argus::launch
