// Manifest errors are found before anything starts, with file, line and field.

#include <gtest/gtest.h>

#include "tests/support/process.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

struct Result {
  int code;
  std::string err;
};

Result check(const std::string& manifest_text) {
  const std::string path = write_temp_file("launch.pbtxt", manifest_text);
  Process p(binary_path("argus"), {"launch", path, "--check"});
  const auto code = p.wait(30s);
  return {code.value_or(-1), p.err() + p.out()};
}

TEST(Manifest, TypoNamesFileLineAndField) {
  const auto r = check("name: \"x\"\nprocess {\n  name: \"cam\"\n  binray: \"argus-camera\"\n}\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("launch.pbtxt:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("binray"), std::string::npos) << r.err;
}

TEST(Manifest, UnknownDependencyDuplicateNameAndMissingBinary) {
  auto r = check("process { name: \"a\" binary: \"argus-camera\" after: \"b\" }\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'b' is not a process of this manifest"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("launch.pbtxt:1:"), std::string::npos) << r.err;

  r = check("process { name: \"a\" binary: \"argus-camera\" }\nprocess { name: \"a\" binary: \"argus-camera\" }\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("launch.pbtxt:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'a' is used twice"), std::string::npos) << r.err;

  r = check("process { name: \"a\" binary: \"argus-teleporter\" }\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("argus-teleporter' is not an executable"), std::string::npos) << r.err;
}

TEST(Manifest, DependencyCycleIsRejected) {
  const auto r = check(
      "process { name: \"a\" binary: \"argus-camera\" after: \"b\" }\n"
      "process { name: \"b\" binary: \"argus-camera\" after: \"a\" }\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("form a cycle"), std::string::npos) << r.err;
}

TEST(Manifest, CheckPrintsTheStartOrder) {
  const auto r = check(
      "process { name: \"late\" binary: \"argus-image-probe\" after: \"early\" }\n"
      "process { name: \"early\" binary: \"argus-camera\" }\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_LT(r.err.find("early"), r.err.find("late")) << r.err;
}

TEST(Manifest, MissingConfigFileIsNamed) {
  const auto r = check("process { name: \"a\" binary: \"argus-camera\" config: \"nope.pbtxt\" }\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nope.pbtxt' not found"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace argus::test
