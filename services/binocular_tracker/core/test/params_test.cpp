// The defaults of every part are valid, and a bad field is named in the error.
#include <gtest/gtest.h>

#include <string>

#include "common/core/error.hpp"
#include "services/binocular_tracker/core/params.hpp"

namespace argus::gaze {
namespace {

TEST(GazeParams, DefaultsAreValid) { EXPECT_NO_THROW(validate(GazeParams{})); }

TEST(GazeParams, SeedValuesAreTheDefaults) {
  const GazeParams p;
  EXPECT_EQ(p.pursuit.command_period_ns, 10'000'000);        // seed 001 §2.3: every 10 ms
  EXPECT_EQ(p.pursuit.vergence.correlation_every_n_frames, 10);  // §2.3: every 10th frame
  EXPECT_DOUBLE_EQ(p.aperture.min_f_number, 1.2);             // Table 1
  EXPECT_DOUBLE_EQ(p.aperture.max_f_number, 16.0);
}

TEST(GazeParams, BadFieldIsNamed) {
  GazeParams p;
  p.target_motion.fovea_px = 8;
  try {
    validate(p);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kUsage);
    EXPECT_NE(std::string(e.what()).find("fovea_px"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace argus::gaze
