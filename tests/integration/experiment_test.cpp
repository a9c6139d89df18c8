// `argus experiment gaze` as a user runs it: real launches of deploy/surveillance over DDS on
// worlds made from seeds. The same seed twice gives the same world file and the same row of
// the table (lockstep runs are deterministic); the table, the CSV and the sheet are written;
// a base world that is not a plaza is refused before anything runs.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "tests/support/domain.hpp"
#include "tests/support/process.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

struct Experiment {
  int exit = -1;
  std::string out, err, dir;
};

Experiment run_experiment(const std::vector<std::string>& extra) {
  DomainLease domain;
  Experiment e;
  e.dir = temp_dir("argus_experiment");
  std::vector<std::string> args{"experiment", "gaze", "--launch", std::string(ARGUS_SOURCE_DIR) + "/deploy/surveillance/launch.pbtxt",
                                "--domain", domain.str(), "-o", e.dir};
  args.insert(args.end(), extra.begin(), extra.end());
  Process p(binary_path("argus"), args);
  e.exit = p.wait(300s * kSanitizerSlowdown).value_or(-1);
  e.out = p.out();
  e.err = p.err();
  return e;
}

TEST(ExperimentGaze, ASeedRunsTheScenarioOnItsWorldAndTheSameSeedGivesTheSameRow) {
  const Experiment a = run_experiment({"--seeds", "7"});
  ASSERT_EQ(a.exit, 0) << a.out << a.err;
  EXPECT_NE(a.out.find("[1/1] seed 7 ("), std::string::npos) << a.out;
  for (const char* f : {"table.md", "table.csv", "sheet.png", "seed_7/world.pbtxt", "seed_7/gaze.png", "seed_7/report.txt"}) {
    EXPECT_TRUE(fs::exists(fs::path(a.dir) / f)) << f;
  }
  const std::string csv = read_all(a.dir + "/table.csv");
  ASSERT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2) << csv;
  const std::string header = csv.substr(0, csv.find('\n'));
  const std::string row = csv.substr(csv.find('\n') + 1);
  const auto column = [](const std::string& line, size_t k) {
    size_t from = 0;
    for (size_t i = 0; i < k; ++i) from = line.find(',', from) + 1;
    return line.substr(from, line.find_first_of(",\n", from) - from);
  };
  ASSERT_EQ(column(header, 9), "ran") << header;
  EXPECT_EQ(column(row, 0), "7") << row;
  EXPECT_EQ(column(row, 9), "1") << "the run ran: " << row;
  // The intruder was cued: the report of the run says so.
  const std::string report = read_all(a.dir + "/seed_7/report.txt");
  EXPECT_NE(report.find("intrusions: "), std::string::npos) << report;
  EXPECT_EQ(report.find("intrusions: 0"), std::string::npos) << report;

  const Experiment b = run_experiment({"--seeds", "7"});
  ASSERT_EQ(b.exit, 0) << b.out << b.err;
  EXPECT_EQ(read_all(a.dir + "/seed_7/world.pbtxt"), read_all(b.dir + "/seed_7/world.pbtxt"));
  EXPECT_EQ(csv, read_all(b.dir + "/table.csv"));
}

TEST(ExperimentGaze, ABaseWorldThatIsNotAPlazaIsRefusedBeforeAnyRun) {
  const std::string city = write_temp_file("city.pbtxt", "scene: CITY\n");
  const Experiment e = run_experiment({"--trials", "3", "--world", city});
  EXPECT_EQ(e.exit, 2) << e.out << e.err;
  EXPECT_NE(e.err.find("must be a PLAZA scene"), std::string::npos) << e.err;
  EXPECT_FALSE(fs::exists(fs::path(e.dir) / "seed_1"));
}

}  // namespace
}  // namespace argus::test
