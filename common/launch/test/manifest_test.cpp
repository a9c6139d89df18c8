#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/core/error.hpp"
#include "common/launch/manifest.hpp"

namespace argus::launch {
namespace {
namespace fs = std::filesystem;

// Manifests name binaries by path here: the test binary does not sit beside the services.
const std::string kBin = std::string(ARGUS_TEST_BIN_DIR);

class ManifestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("argus_manifest_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    std::ofstream(dir_ / "cam.pbtxt") << "rate_hz: 5\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& text) {
    std::ofstream(dir_ / "launch.pbtxt") << text;
    return (dir_ / "launch.pbtxt").string();
  }
  fs::path dir_;
};

TEST_F(ManifestTest, PlanResolvesBinariesConfigsAndStartOrder) {
  const auto path = write(
      "name: \"s\"\ndomain_id: 9\n"
      "process { name: \"probe\" binary: \"" + kBin + "/argus-image-probe\" after: \"camera\"\n"
      "  ready { first_sample_topic: \"camera/image\" timeout_s: 2.5 }\n"
      "  env { name: \"X\" value: \"1\" } args: \"--count\" args: \"3\" ends_run: true }\n"
      "process { name: \"camera\" binary: \"" + kBin + "/argus-camera\" config: \"cam.pbtxt\"\n"
      "  restart { policy: ON_FAILURE max_restarts: 4 backoff_s: 0.25 } }\n");
  const LaunchPlan plan = load_plan(path, {});
  EXPECT_EQ(plan.name, "s");
  EXPECT_EQ(plan.domain_id, 9u);
  ASSERT_EQ(plan.processes.size(), 2u);
  const ProcessPlan& cam = plan.processes[0];  // dependencies first
  const ProcessPlan& probe = plan.processes[1];
  EXPECT_EQ(cam.name, "camera");
  EXPECT_EQ(cam.args, (std::vector<std::string>{"--config", (dir_ / "cam.pbtxt").string(), "--set",
                                                 "name=camera"}));
  EXPECT_TRUE(cam.restart_on_failure);
  EXPECT_EQ(cam.max_restarts, 4);
  EXPECT_EQ(cam.backoff.count(), 250);
  EXPECT_EQ(cam.ready, ReadyRule::kStatus);  // the default rule
  EXPECT_EQ(probe.ready, ReadyRule::kFirstSample);
  EXPECT_EQ(probe.ready_topic, "camera/image");
  EXPECT_EQ(probe.ready_timeout.count(), 2500);
  EXPECT_EQ(probe.env.at("X"), "1");
  EXPECT_EQ(probe.args.back(), "3");
  EXPECT_TRUE(probe.ends_run);
}

TEST_F(ManifestTest, DomainOverrideAndSet) {
  const auto path = write("process { name: \"a\" binary: \"" + kBin + "/argus-camera\" }\n");
  LaunchOverrides o;
  o.domain = 17;
  o.sets = {"grace_period_s=7"};
  const LaunchPlan plan = load_plan(path, o);
  EXPECT_EQ(plan.domain_id, 17u);
  EXPECT_EQ(plan.grace.count(), 7000);
}

// Secure across hosts: `peers` go with a keystore, and a wrong one is named before anything starts.
TEST_F(ManifestTest, PeersNeedAKeystoreAndEachMustBeAnAddress) {
  for (const char* id : {"launch", "a"}) fs::create_directories(dir_ / "ks" / "identities" / id);
  const std::string process = "process { name: \"a\" binary: \"" + kBin + "/argus-camera\" }\n";
  const LaunchPlan plan = load_plan(write("keystore: \"ks\"\npeers: \"10.0.0.2\"\npeers: \"10.0.0.3\"\n" + process), {});
  EXPECT_EQ(plan.peers, (std::vector<std::string>{"10.0.0.2", "10.0.0.3"}));
  const auto error_of = [&](const std::string& text) {
    try {
      (void)load_plan(write(text), {});
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string no_keystore = error_of("peers: \"10.0.0.2\"\n" + process);
  EXPECT_NE(no_keystore.find("peers"), std::string::npos) << no_keystore;
  EXPECT_NE(no_keystore.find("set a keystore too"), std::string::npos) << no_keystore;
  const std::string bad = error_of("keystore: \"ks\"\npeers: \"10.0.0.300\"\n" + process);
  EXPECT_NE(bad.find("'10.0.0.300' in the secure peers is not an IPv4 address"), std::string::npos) << bad;
}

TEST_F(ManifestTest, TwoProcessesCannotBothEndTheRun) {
  const auto path = write(
      "process { name: \"a\" binary: \"" + kBin + "/argus-camera\" ends_run: true }\n"
      "process { name: \"b\" binary: \"" + kBin + "/argus-camera\" ends_run: true }\n");
  try {
    (void)load_plan(path, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("only one process can end the run"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("launch.pbtxt:2:"), std::string::npos) << e.what();
  }
}

TEST_F(ManifestTest, EmptyManifestIsRejected) {
  EXPECT_THROW((void)load_plan(write("name: \"x\"\n"), {}), Error);
}

}  // namespace
}  // namespace argus::launch
