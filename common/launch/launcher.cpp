#include "common/launch/launcher.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "argus/msg/systemPubSubTypes.h"
#include "common/core/error.hpp"
#include "common/core/log.hpp"
#include "common/dds/discovery.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/raw_type.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/topics.hpp"
#include "common/launch/child_process.hpp"
#include "common/launch/output_mux.hpp"
#include "common/launch/shm_files.hpp"

namespace argus::launch {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

enum class State { kWaiting, kStarting, kReady, kBackoff, kExited };

struct Child {
  const ProcessPlan* plan = nullptr;
  State state = State::kWaiting;
  pid_t pid = -1;
  int restarts = 0;
  int log_fd = -1;
  Clock::time_point started{}, restart_at{}, last_wait_note{};
  std::optional<int> last_exit;
  bool ever_ready = false;
  std::set<std::string> shm;  // /dev/shm files it was seen to map
};

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string fixed1(double v) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << v;
  return out.str();
}

std::string make_run_dir(const LaunchPlan& plan) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  fs::path dir = fs::path(plan.run_root) / (plan.name + "-" + stamp);
  for (int i = 2; fs::exists(dir); ++i) {
    dir = fs::path(plan.run_root) / (plan.name + "-" + stamp + "-" + std::to_string(i));
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw runtime_error("cannot create the run folder " + dir.string() + ": " + ec.message());
  return fs::absolute(dir).string();
}

std::string ready_rule_text(const ProcessPlan& p) {
  switch (p.ready) {
    case ReadyRule::kStarted: return "started";
    case ReadyRule::kStatus: return "its status READY on " + std::string(topics::kServiceStatus);
    case ReadyRule::kFirstSample: return "a first sample on '" + p.ready_topic + "'";
  }
  return "?";
}

// The launcher's view of DDS: service status of every process and first samples on topics.
class ReadinessWatch {
 public:
  ReadinessWatch(uint32_t domain, const std::string& keystore, const std::vector<std::string>& peers)
      : status_participant_(options(domain, "argus-launch", keystore, peers, &monitor_)),
        status_(status_participant_, topics::kServiceStatus, qos::kStatus,
                dds::ReaderOptions{1024}),
        // Raw readers use a participant of their own (a type name has one serializer per
        // participant, and system/status is read typed above).
        raw_participant_(options(domain, "argus-launch-probe", keystore, peers, nullptr)) {}

  // READY (or later) reported by the process `name` with this pid.
  bool status_ready(const std::string& name, pid_t pid) {
    msg::ServiceStatus s;
    while (status_.take(s)) {
      latest_[s.service().to_string()] = {static_cast<pid_t>(s.pid()), s.state()};
    }
    const auto it = latest_.find(name);
    if (it == latest_.end() || it->second.first != pid) return false;
    const auto st = it->second.second;
    return st == msg::SERVICE_READY || st == msg::SERVICE_RUNNING || st == msg::SERVICE_DEGRADED;
  }

  bool first_sample(const std::string& topic) {
    auto it = samplers_.find(topic);
    if (it == samplers_.end()) {
      const auto type = monitor_.wait_for_writer(topic, 0ms);
      if (!type) return false;
      it = samplers_
               .emplace(topic, std::make_unique<dds::RawReader>(raw_participant_, topic, *type,
                                                                qos::kMonitor,
                                                                dds::ReaderOptions{4}))
               .first;
    }
    return it->second->received() > 0;
  }

 private:
  static dds::ParticipantOptions options(uint32_t domain, const std::string& name, const std::string& keystore,
                                         const std::vector<std::string>& peers, dds::DiscoveryMonitor* listener) {
    dds::ParticipantOptions o;
    o.domain_id = domain;
    o.name = name;
    o.listener = listener;
    o.security_keystore = keystore;
    o.secure_peers = peers;
    o.security_identity = kLauncherIdentity;
    // UDP only: the launcher must outlive any child, also one killed inside a Fast DDS
    // shared-memory lock (see the profile's comment).
    o.participant_profile = qos::kParticipantUdp;
    return o;
  }
  dds::DiscoveryMonitor monitor_;  // outlives the participant it listens to
  dds::Participant status_participant_;
  dds::Reader<msg::ServiceStatusPubSubType> status_;
  dds::Participant raw_participant_;
  std::map<std::string, std::unique_ptr<dds::RawReader>> samplers_;
  std::map<std::string, std::pair<pid_t, msg::ServiceState>> latest_;
};

}  // namespace

Launcher::Launcher(LaunchPlan plan, LauncherOptions options)
    : plan_(std::move(plan)), options_(options) {}

int Launcher::run(app::ShutdownSignal& shutdown) {
  run_dir_ = make_run_dir(plan_);
  OutputMux mux(options_.colour, options_.echo);
  const int launch_log = ::open((fs::path(run_dir_) / "launch.log").c_str(),
                                O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  auto say = [&](const std::string& line) {
    mux.say(line);
    if (launch_log >= 0) {
      const std::string l = line + "\n";
      (void)!::write(launch_log, l.data(), l.size());
    }
  };
  say("scenario '" + plan_.name + "' from " + plan_.manifest_path + ": " +
      std::to_string(plan_.processes.size()) + " processes on DDS domain " +
      std::to_string(plan_.domain_id) + "; run folder " + run_dir_);

  auto watch = std::make_unique<ReadinessWatch>(plan_.domain_id, plan_.keystore, plan_.peers);
  std::vector<Child> children(plan_.processes.size());
  std::map<std::string, Child*> by_name;
  for (size_t i = 0; i < children.size(); ++i) {
    children[i].plan = &plan_.processes[i];
    by_name[plan_.processes[i].name] = &children[i];
  }
  std::vector<Child*> start_sequence;  // for the reverse-order stop

  auto start = [&](Child& c) {
    const ProcessPlan& p = *c.plan;
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw runtime_error("pipe failed");
    if (c.log_fd < 0) {
      c.log_fd = ::open((fs::path(run_dir_) / (p.name + ".log")).c_str(),
                        O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    }
    SpawnSpec spec;
    spec.binary = p.binary;
    // "${RUN_DIR}" in an argument is this run's folder (outputs beside the logs).
    spec.args = p.args;
    for (auto& a : spec.args) {
      for (auto at = a.find("${RUN_DIR}"); at != std::string::npos;
           at = a.find("${RUN_DIR}", at + run_dir_.size())) {
        a.replace(at, 10, run_dir_);
      }
    }
    spec.env = p.env;
    spec.env["ARGUS_DOMAIN"] = std::to_string(plan_.domain_id);
    spec.env["ARGUS_RUN_DIR"] = run_dir_;
    if (!plan_.keystore.empty()) {
      spec.env["ARGUS_SECURITY_KEYSTORE"] = plan_.keystore;
      spec.env["ARGUS_SECURITY_IDENTITY"] = p.name;
      if (!plan_.peers.empty()) {
        std::string peers;
        for (const auto& h : plan_.peers) peers += (peers.empty() ? "" : ",") + h;
        spec.env["ARGUS_DDS_PEERS"] = peers;
      }
    }
    spec.stdout_fd = fds[1];
    spec.stderr_fd = fds[1];
    c.pid = spawn(spec);
    ::close(fds[1]);
    mux.add(fds[0], p.name, c.log_fd);
    c.started = c.last_wait_note = Clock::now();
    c.state = State::kStarting;
    if (std::find(start_sequence.begin(), start_sequence.end(), &c) == start_sequence.end()) {
      start_sequence.push_back(&c);
    }
    std::string cmd = fs::path(p.binary).filename().string();
    for (const auto& a : spec.args) cmd += " " + a;
    say("started " + p.name + " (pid " + std::to_string(c.pid) + "): " + cmd);
  };

  int result = -1;
  std::string reason;
  bool all_ready_said = false;
  auto last_shm_scan = Clock::now();

  while (result < 0) {
    if (shutdown.requested()) {
      result = 0;
      reason = "stop signal";
      break;
    }
    // 1. Exits (crash, kill -9, normal end): seen within one loop period.
    for (auto& c : children) {
      if (c.pid <= 0) continue;
      const auto code = try_reap(c.pid);
      if (!code) continue;
      const ProcessPlan& p = *c.plan;
      c.last_exit = *code;
      c.pid = -1;
      const auto freed = remove_unused_shm_files(c.shm);
      const bool failed = *code != 0;
      const std::string what = p.name + " exited (" + describe_exit(*code) + ")";
      if (failed && p.restart_on_failure && c.restarts < p.max_restarts) {
        const auto wait = p.backoff * (1 << std::min(c.restarts, 10));
        c.restart_at = Clock::now() + wait;
        c.state = State::kBackoff;
        say(what + "; restart " + std::to_string(c.restarts + 1) + "/" +
            std::to_string(p.max_restarts) + " in " + fixed1(std::chrono::duration<double>(wait).count()) +
            " s" + (freed.empty() ? "" : "; removed " + std::to_string(freed.size()) + " stale /dev/shm files"));
        continue;
      }
      c.state = State::kExited;
      if (p.ends_run) {
        result = *code;
        reason = what;
      } else if (p.required) {
        result = *code;
        reason = "required process " + what;
      } else {
        say(what + "; not required, the run goes on");
      }
    }
    if (result >= 0) break;

    const auto now = Clock::now();
    // 2. Restarts after their back-off.
    for (auto& c : children) {
      if (c.state == State::kBackoff && now >= c.restart_at) {
        ++c.restarts;
        start(c);
      }
    }
    // 3. Processes whose dependencies are all ready.
    for (auto& c : children) {
      if (c.state != State::kWaiting) continue;
      const bool deps_ready = std::all_of(c.plan->after.begin(), c.plan->after.end(),
                                          [&](const std::string& d) { return by_name[d]->ever_ready; });
      if (deps_ready) start(c);
    }
    // 4. Readiness.
    for (auto& c : children) {
      if (c.state != State::kStarting) continue;
      const ProcessPlan& p = *c.plan;
      bool ready = false;
      switch (p.ready) {
        case ReadyRule::kStarted: ready = true; break;
        case ReadyRule::kStatus: ready = watch->status_ready(p.name, c.pid); break;
        case ReadyRule::kFirstSample: ready = watch->first_sample(p.ready_topic); break;
      }
      if (ready) {
        c.state = State::kReady;
        c.ever_ready = true;
        say(p.name + " ready (" + ready_rule_text(p) + ") after " + fixed1(seconds_since(c.started)) + " s");
      } else if (Clock::now() - c.started > p.ready_timeout) {
        result = 1;
        reason = p.name + ": not ready after " +
                 fixed1(std::chrono::duration<double>(p.ready_timeout).count()) +
                 " s (waiting for " + ready_rule_text(p) + ")";
      } else if (Clock::now() - c.last_wait_note > 2s) {
        c.last_wait_note = Clock::now();
        say("waiting for " + p.name + ": " + ready_rule_text(p) + " (" +
            fixed1(seconds_since(c.started)) + " s of " +
            fixed1(std::chrono::duration<double>(p.ready_timeout).count()) + " s)");
      }
    }
    if (result >= 0) break;
    if (!all_ready_said && std::all_of(children.begin(), children.end(),
                                       [](const Child& c) { return c.ever_ready; })) {
      all_ready_said = true;
      say("all " + std::to_string(children.size()) + " processes ready");
    }
    // 5. Remember the shared memory of each child, to clean up after a crash.
    if (Clock::now() - last_shm_scan > 250ms) {
      last_shm_scan = Clock::now();
      for (auto& c : children) {
        if (c.pid > 0) {
          const auto files = mapped_shm_files(c.pid);
          c.shm.insert(files.begin(), files.end());
        }
      }
    }
    shutdown.wait_for(20ms);
  }

  // Stop in reverse start order: SIGTERM, SIGKILL after the grace period.
  say("stopping (" + reason + ")");
  for (auto it = start_sequence.rbegin(); it != start_sequence.rend(); ++it) {
    Child& c = **it;
    if (c.pid <= 0) continue;
    const auto files = mapped_shm_files(c.pid);
    c.shm.insert(files.begin(), files.end());
    const int code = terminate(c.pid, plan_.grace);
    c.last_exit = code;
    c.pid = -1;
    say("stopped " + c.plan->name + " (" + describe_exit(code) + ")");
  }
  watch.reset();  // the launcher's own participants go before the clean-up
  mux.drain(2000);
  std::set<std::string> all_shm;
  for (const auto& c : children) all_shm.insert(c.shm.begin(), c.shm.end());
  const auto removed = remove_unused_shm_files(all_shm, ::getpid());
  {
    // For whoever checks the run afterwards (the test harness): every /dev/shm file a process
    // of this run was seen to map.
    std::ofstream list(fs::path(run_dir_) / "shm_files.txt");
    for (const auto& f : all_shm) list << f << "\n";
  }
  if (!removed.empty()) {
    say("removed " + std::to_string(removed.size()) + " /dev/shm files left by stopped processes");
  }
  for (const auto& c : children) {
    std::string line = "  " + c.plan->name + ": ";
    line += c.last_exit ? describe_exit(*c.last_exit) : std::string("never started");
    if (c.restarts > 0) line += ", restarted " + std::to_string(c.restarts) + " times";
    say(line);
    if (c.log_fd >= 0) ::close(c.log_fd);
  }
  say(std::string("run ended: ") + reason + "; exit code " + std::to_string(result) +
      "; logs in " + run_dir_);
  if (launch_log >= 0) ::close(launch_log);
  return result;
}

}  // namespace argus::launch
