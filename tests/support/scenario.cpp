#include "tests/support/scenario.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <stdexcept>
#include <thread>

#include "common/launch/shm_files.hpp"

namespace argus::test {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {
// Temp folders of this test process, removed when it exits.
struct TempFolders {
  std::vector<fs::path> dirs;
  ~TempFolders() {
    for (const auto& d : dirs) {
      std::error_code ec;
      if (std::getenv("ARGUS_KEEP_TEST_FILES") == nullptr) fs::remove_all(d, ec);
    }
  }
  fs::path make(const std::string& prefix) {
    dirs.push_back(fs::temp_directory_path() / unique_name(prefix));
    fs::create_directories(dirs.back());
    return dirs.back();
  }
};
TempFolders& temp_folders() {
  static TempFolders t;
  return t;
}
}  // namespace

std::string temp_dir(const std::string& prefix) { return temp_folders().make(prefix).string(); }

std::string write_temp_file(const std::string& name, const std::string& text) {
  const fs::path p = temp_folders().make("argus_file") / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string deployed_manifest(const std::string& scenario) {
  const std::string dir = std::string(ARGUS_SOURCE_DIR) + "/deploy/" + scenario + "/";
  std::ifstream in(dir + "launch.pbtxt");
  if (!in) throw std::runtime_error("no manifest " + dir + "launch.pbtxt");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const std::regex config(R"re(config:\s*"([^"/][^"]*)")re");
  return std::regex_replace(text, config, "config: \"" + dir + "$1\"");
}

std::string find_file(const std::string& dir, const std::string& filename) {
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    if (e.path().filename() == filename) return e.path().string();
  }
  return {};
}

double report_value(const std::string& text, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(name + ": ([-0-9.]+)"))) return -1;
  return std::stod(m[1]);
}

Scenario::Scenario(const std::string& manifest, const std::vector<std::string>& extra_args,
                   const std::map<std::string, std::string>& env)
    : extra_args_(extra_args), run_root_(temp_folders().make("argus_runs").string()) {
  std::vector<std::string> args{"launch", manifest, "--domain", domain_.str(), "--run-root",
                                run_root_};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  launcher_ = std::make_unique<Process>(binary_path("argus"), args, env);
}

Scenario::~Scenario() {
  participant_.reset();
  if (launcher_->running()) (void)stop(SIGTERM, 30s);
}

bool Scenario::wait_ready(std::chrono::milliseconds timeout) {
  return eventually([&] { return output().find(" processes ready") != std::string::npos; },
                    timeout);
}

bool Scenario::wait_for_output(const std::string& text, std::chrono::milliseconds timeout,
                               int count) {
  return eventually(
      [&] {
        const std::string out = output();
        int n = 0;
        for (size_t pos = out.find(text); pos != std::string::npos; pos = out.find(text, pos + 1)) {
          ++n;
        }
        return n >= count;
      },
      timeout);
}

std::optional<pid_t> Scenario::pid_of(const std::string& name) const {
  const std::regex re("started " + name + " \\(pid (\\d+)\\)");
  const std::string out = output();
  std::optional<pid_t> pid;
  for (std::sregex_iterator it(out.begin(), out.end(), re), end; it != end; ++it) {
    pid = static_cast<pid_t>(std::stol((*it)[1]));
  }
  return pid;
}

std::vector<pid_t> Scenario::all_pids() const {
  static const std::regex re("started [^ ]+ \\(pid (\\d+)\\)");
  const std::string out = output();
  std::vector<pid_t> pids;
  for (std::sregex_iterator it(out.begin(), out.end(), re), end; it != end; ++it) {
    pids.push_back(static_cast<pid_t>(std::stol((*it)[1])));
  }
  return pids;
}

std::string Scenario::run_dir() const {
  static const std::regex re("run folder ([^\\s]+)");
  std::smatch m;
  const std::string out = output();
  return std::regex_search(out, m, re) ? m[1].str() : std::string();
}

dds::Participant& Scenario::participant() {
  if (!participant_) {
    dds::ParticipantOptions o;
    o.domain_id = domain_.id();
    o.profiles_file = std::string(ARGUS_SOURCE_DIR) + "/deploy/profiles/argus_default.xml";
    o.name = "test";
    // A secure run (--keystore K among the launcher's arguments): the test is identity "test".
    for (size_t i = 0; i + 1 < extra_args_.size(); ++i) {
      if (extra_args_[i] == "--keystore") o.security_keystore = extra_args_[i + 1];
    }
    o.security_identity = "test";
    participant_ = std::make_unique<dds::Participant>(o);
  }
  return *participant_;
}

std::optional<int> Scenario::stop(int sig, std::chrono::milliseconds timeout) {
  // The test's own participant goes first: it maps the run's port files, and the launcher
  // removes only what nobody maps when it cleans up.
  participant_.reset();
  launcher_->signal(sig);
  return launcher_->wait(timeout);
}

std::optional<int> Scenario::wait_exit(std::chrono::milliseconds timeout) {
  const auto code = launcher_->wait(timeout * kSanitizerSlowdown);
  participant_.reset();
  return code;
}

void Scenario::expect_clean(bool dds_ran) {
  participant_.reset();
  EXPECT_FALSE(launcher_->running()) << "the launcher is still running";
  for (const pid_t pid : all_pids()) {
    // Reaped children are gone; an orphan would still answer kill(pid, 0).
    const bool alive = ::kill(pid, 0) == 0 &&
                       fs::exists("/proc/" + std::to_string(pid)) &&
                       [&] {
                         std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
                         std::string a, b, state;
                         stat >> a >> b >> state;
                         return state != "Z";
                       }();
    EXPECT_FALSE(alive) << "process " << pid << " of the run is still alive";
  }
  const std::string dir = run_dir();
  ASSERT_FALSE(dir.empty()) << output();
  std::ifstream list(fs::path(dir) / "shm_files.txt");
  ASSERT_TRUE(list.good()) << "no shm_files.txt in " << dir;
  // This test process is not counted: its participant is gone, and what Fast DDS still keeps
  // mapped in its process-wide cache would be left behind when the test exits.
  const auto in_use = launch::shm_files_in_use(::getpid());
  std::string f;
  int listed = 0;
  while (std::getline(list, f)) {
    ++listed;
    if (in_use.count(f) != 0) continue;  // another live process shares it (a port file)
    // The file and Fast DDS' unmapped companions: its "_el" lock and a port's semaphore.
    const std::string name = fs::path(f).filename().string();
    for (const std::string& g : {f, f + "_el", "/dev/shm/sem." + name + "_mutex"}) {
      EXPECT_FALSE(fs::exists(g)) << g << " left in /dev/shm (run folder " << dir << ")";
    }
  }
  if (dds_ran) {
    EXPECT_GT(listed, 0) << "the launcher saw no /dev/shm file at all: is the bookkeeping broken?";
  }
}

}  // namespace argus::test
