#pragma once
// The integration-test harness: runs a launch manifest with `argus launch` on a domain of its
// own, waits for readiness and for lines of output, gives the test a DDS participant on the
// same domain to collect messages, stops everything, and checks that nothing is left running
// and nothing is left in /dev/shm.
//
//   Scenario s(manifest);
//   ASSERT_TRUE(s.wait_ready(20s)) << s.output();
//   auto images = s.collect<msg::ImagePubSubType>("camera/image", qos::kImageStream, 5, 10s);
//   EXPECT_EQ(s.stop(), 0);
//   s.expect_clean();

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "tests/support/domain.hpp"
#include "tests/support/process.hpp"

namespace argus::test {

class Scenario {
 public:
  /// Starts `argus launch manifest --domain <own> --run-root <temp>` plus `extra_args`, with
  /// `env` added to the environment of the launcher (and so of every process it starts).
  explicit Scenario(const std::string& manifest, const std::vector<std::string>& extra_args = {},
                    const std::map<std::string, std::string>& env = {});
  ~Scenario();

  [[nodiscard]] uint32_t domain() const { return domain_.id(); }
  /// Everything the launcher printed so far (its own lines and its children's, prefixed).
  [[nodiscard]] std::string output() const { return launcher_->out() + launcher_->err(); }
  /// Waits for "all N processes ready".
  bool wait_ready(std::chrono::milliseconds timeout);
  /// Waits until the output contains `text` (at least `count` times).
  bool wait_for_output(const std::string& text, std::chrono::milliseconds timeout, int count = 1);
  /// Pid of a process as the launcher last started it ("started NAME (pid N)").
  [[nodiscard]] std::optional<pid_t> pid_of(const std::string& name) const;
  /// All pids the launcher ever started.
  [[nodiscard]] std::vector<pid_t> all_pids() const;
  /// The run folder.
  [[nodiscard]] std::string run_dir() const;

  /// A participant of the test on the scenario's domain (created on first use).
  dds::Participant& participant();
  /// Collects `count` messages of `topic`, or what came within `timeout`.
  template <typename PubSubType>
  std::vector<typename PubSubType::type> collect(const std::string& topic, const std::string& qos,
                                                 size_t count, std::chrono::milliseconds timeout) {
    dds::Reader<PubSubType> reader(participant(), topic, qos, dds::ReaderOptions{count + 16});
    std::vector<typename PubSubType::type> out;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    typename PubSubType::type m;
    while (out.size() < count && std::chrono::steady_clock::now() < deadline) {
      if (reader.take(m, nullptr, std::chrono::milliseconds(50))) out.push_back(m);
    }
    return out;
  }

  /// Drops the test's participant, then SIGTERM (or `sig`) to the launcher; its exit code,
  /// nullopt if it did not exit in time.
  std::optional<int> stop(int sig = 15, std::chrono::milliseconds timeout = std::chrono::seconds(30));
  /// Waits for the launcher to end by itself (kSanitizerSlowdown times longer in sanitizer builds).
  std::optional<int> wait_exit(std::chrono::milliseconds timeout);
  /// The launcher process (to kill it in tests of the launcher itself).
  [[nodiscard]] Process& launcher() { return *launcher_; }

  /// Google Test assertions: no process of the run is alive, and no /dev/shm file any of them
  /// mapped is left that no living process maps. Call after stop(); drops participant().
  /// `dds_ran`: the run's processes got as far as DDS, so the launcher must have seen files.
  void expect_clean(bool dds_ran = true);

 private:
  DomainLease domain_;
  std::vector<std::string> extra_args_;
  std::string run_root_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<Process> launcher_;
};

/// A fresh empty folder, removed at exit.
[[nodiscard]] std::string temp_dir(const std::string& prefix = "argus_tmp");

/// Writes `text` to a fresh file in a temp folder removed at exit; returns its path.
[[nodiscard]] std::string write_temp_file(const std::string& name, const std::string& text);

/// The text of a deployed scenario's manifest (deploy/<scenario>/launch.pbtxt) with every
/// `config: "file"` made absolute, for a test that edits it and writes it elsewhere.
[[nodiscard]] std::string deployed_manifest(const std::string& scenario);

/// The first file called `filename` under `dir`, searched recursively (a run folder's
/// recording); "" if there is none.
[[nodiscard]] std::string find_file(const std::string& dir, const std::string& filename);

/// The number after "name: " in the text of an `argus report` ("time_s: 83.2"); -1 if absent.
[[nodiscard]] double report_value(const std::string& text, const std::string& name);

}  // namespace argus::test
