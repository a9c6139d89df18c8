#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "common/core/error.hpp"
#include "common/dds/participant.hpp"

namespace argus::dds {
namespace {

// The environment is process-global: a test of one variable unsets it first and restores it.
class EnvVarTest : public ::testing::Test {
 protected:
  explicit EnvVarTest(const char* name) : name_(name) {}
  void SetUp() override {
    if (const char* v = std::getenv(name_)) saved_ = v;
    ::unsetenv(name_);
  }
  void TearDown() override {
    if (saved_) ::setenv(name_, saved_->c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> saved_;
};

class DomainTest : public EnvVarTest {
 protected:
  DomainTest() : EnvVarTest("ARGUS_DOMAIN") {}
};

TEST_F(DomainTest, ConfigValueWhenNothingElse) { EXPECT_EQ(resolve_domain(std::nullopt, 7), 7u); }

TEST_F(DomainTest, EnvironmentBeatsConfig) {
  ::setenv("ARGUS_DOMAIN", "12", 1);
  EXPECT_EQ(resolve_domain(std::nullopt, 7), 12u);
}

TEST_F(DomainTest, FlagBeatsEnvironment) {
  ::setenv("ARGUS_DOMAIN", "12", 1);
  EXPECT_EQ(resolve_domain(3u, 7), 3u);
}

TEST_F(DomainTest, BadEnvironmentIsAUsageError) {
  for (const char* bad : {"abc", "12x", "-1", "233"}) {
    ::setenv("ARGUS_DOMAIN", bad, 1);
    try {
      (void)resolve_domain(std::nullopt, 0);
      ADD_FAILURE() << bad << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kUsage);
      EXPECT_NE(std::string(e.what()).find("ARGUS_DOMAIN"), std::string::npos);
    }
  }
}

TEST_F(DomainTest, DomainAbove232IsRejected) {
  EXPECT_THROW((void)resolve_domain(233u, 0), Error);
}

TEST(ProfilesFile, MissingFileIsAUsageErrorNamingIt) {
  ParticipantOptions o;
  o.profiles_file = "/nonexistent/argus.xml";
  try {
    Participant p(o);
    FAIL() << "participant created without its profile";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kUsage);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/argus.xml"), std::string::npos);
  }
}

class ParticipantProfileTest : public EnvVarTest {
 protected:
  ParticipantProfileTest() : EnvVarTest("ARGUS_DDS_PARTICIPANT") {}
};

TEST_F(ParticipantProfileTest, ConfigThenEnvironmentThenTheSharedMemoryDefault) {
  EXPECT_EQ(resolve_participant_profile(""), "argus_participant");
  ::setenv("ARGUS_DDS_PARTICIPANT", "argus_participant_udp", 1);
  EXPECT_EQ(resolve_participant_profile(""), "argus_participant_udp");
  EXPECT_EQ(resolve_participant_profile("argus_participant"), "argus_participant") << "the config wins";
}

TEST_F(ParticipantProfileTest, AnUnknownProfileFromTheEnvironmentIsAUsageErrorNamingIt) {
  ::setenv("ARGUS_DDS_PARTICIPANT", "argus_participant_tcp", 1);
  try {
    Participant p(ParticipantOptions{});
    FAIL() << "participant created with a profile the file does not have";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kUsage);
    const std::string what = e.what();
    EXPECT_NE(what.find("argus_participant_tcp"), std::string::npos) << what;
    EXPECT_NE(what.find("ARGUS_DDS_PARTICIPANT"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace argus::dds
