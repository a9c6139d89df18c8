// `argus calibrate lens` as a user runs it on the shipped eyes' config: the rows it writes are
// the gaze config's, the sharpest focus is the thin lens' own, and a table that cannot
// determine the polynomial is a clear error.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "binocular_tracker.pb.h"
#include "common/config/loader.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

struct CalibrateRun {
  int exit = -1;
  std::string output;
};

CalibrateRun calibrate(const std::vector<std::string>& extra) {
  std::vector<std::string> args{"calibrate", "lens", "--camera",
                                std::string(ARGUS_SOURCE_DIR) + "/deploy/surveillance/camera_head.pbtxt"};
  args.insert(args.end(), extra.begin(), extra.end());
  Process p(binary_path("argus"), args);
  const auto code = p.wait(120s);
  return {code ? *code : -1, p.out() + p.err()};
}

TEST(CalibrateLens, WritesRowsTheGazeConfigLoadsAndFindsTheThinLensFocus) {
  const std::string rows = temp_dir() + "/lens_rows.pbtxt";
  const CalibrateRun r = calibrate({"--zooms", "12.5", "25", "50", "75", "--distances", "1.5", "3", "5", "8", "-o", rows});
  ASSERT_EQ(r.exit, 0) << r.output;
  EXPECT_NE(r.output.find("worst error of the sharpest focus"), std::string::npos) << r.output;
  // The rows as a gaze config: the loader takes them, one per zoom and distance, each the
  // lens' 1 / distance within 1e-3 dpt.
  config::BinocularTrackerConfig cfg;
  config::LoadedConfig loaded;
  ASSERT_NO_THROW(config::load(rows, {}, &cfg, &loaded));
  ASSERT_EQ(cfg.lens().calibration_size(), 16);
  EXPECT_EQ(cfg.lens().order(), 3u);
  for (const auto& s : cfg.lens().calibration()) {
    EXPECT_NEAR(s.focus_dioptre(), 1.0 / s.distance_m(), 1e-3) << s.zoom_mm() << " mm " << s.distance_m() << " m";
  }
}

TEST(CalibrateLens, ATableThatCannotDetermineThePolynomialIsAClearError) {
  const CalibrateRun r = calibrate({"--zooms", "25", "--distances", "2", "4", "--order", "2"});
  EXPECT_EQ(r.exit, 1) << r.output;
  EXPECT_NE(r.output.find("give more zooms and distances or a lower --order"), std::string::npos) << r.output;
  const CalibrateRun bad = calibrate({"--order", "0"});
  EXPECT_EQ(bad.exit, 2) << bad.output;
}

}  // namespace
}  // namespace argus::test
