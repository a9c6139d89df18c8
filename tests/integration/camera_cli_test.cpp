// argus-camera as a user meets it: --help, --version, bad configs, missing and damaged input.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>

#include "tests/support/domain.hpp"
#include "tests/support/process.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kVtest = std::string(OPENCV_DATA_DIR) + "/vtest.avi";

class CameraCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / unique_name("argus_cli");
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // Runs argus-camera to its end on this test's own domain.
  int run(std::vector<std::string> args, std::string* out, std::string* err) {
    args.insert(args.begin(), {"--domain", domain_.str()});
    Process p(binary_path("argus-camera"), args);
    const auto code = p.wait(60s);
    *out = p.out();
    *err = p.err();
    return code.value_or(-1);
  }
  DomainLease domain_;
  fs::path dir_;
};

TEST_F(CameraCli, HelpListsTheConventionsAndExitsZero) {
  std::string out, err;
  EXPECT_EQ(run({"--help"}, &out, &err), 0);
  for (const char* opt : {"--config", "--set", "--domain", "--source", "--rate", "--frames",
                          "--topic", "--loop", "--version", "Exit codes"}) {
    EXPECT_NE(out.find(opt), std::string::npos) << opt << " missing from --help";
  }
  EXPECT_EQ(run({"--version"}, &out, &err), 0);
  EXPECT_NE(out.find("argus-camera 0."), std::string::npos) << out;
}

TEST_F(CameraCli, UnknownFlagIsAUsageError) {
  std::string out, err;
  EXPECT_EQ(run({"--fps", "3"}, &out, &err), 2);
  EXPECT_NE(err.find("--fps"), std::string::npos) << err;
}

TEST_F(CameraCli, BadConfigExitsTwoNamingFileLineAndField) {
  const std::string cfg = path("camera.pbtxt");
  std::ofstream(cfg) << "name: \"cam\"\n# the rate\nrate_hz: 5000\n";
  std::string out, err;
  EXPECT_EQ(run({"--config", cfg}, &out, &err), 2);
  EXPECT_NE(err.find(cfg + ":3:1: field 'rate_hz': 5000 is above the maximum 1000"),
            std::string::npos)
      << err;

  std::ofstream(cfg) << "name: \"cam\"\noutput { widht_px: 3 }\n";
  EXPECT_EQ(run({"--config", cfg}, &out, &err), 2);
  EXPECT_NE(err.find(cfg + ":2:"), std::string::npos) << err;
  EXPECT_NE(err.find("widht_px"), std::string::npos) << err;

  std::ofstream(cfg) << "output { width_px: 320 }\n";  // height missing: consistency check
  EXPECT_EQ(run({"--config", cfg}, &out, &err), 2);
  EXPECT_NE(err.find("field 'output.width_px'"), std::string::npos) << err;
}

TEST_F(CameraCli, MissingVideoExitsTwoWithAClearMessage) {
  std::string out, err;
  EXPECT_EQ(run({"--source", "video:" + path("nope.avi")}, &out, &err), 2);
  EXPECT_NE(err.find("nope.avi' does not exist"), std::string::npos) << err;
  EXPECT_EQ(run({"--source", "webcam"}, &out, &err), 2);
  EXPECT_NE(err.find("expected video:PATH"), std::string::npos) << err;
}

TEST_F(CameraCli, TruncatedVideoPublishesWhatDecodesAndExitsZero) {
  const std::string cut = path("cut.avi");
  {
    std::ifstream in(kVtest, std::ios::binary);
    std::vector<char> part(static_cast<size_t>(fs::file_size(kVtest) / 3));
    in.read(part.data(), static_cast<std::streamsize>(part.size()));
    std::ofstream(cut, std::ios::binary).write(part.data(), static_cast<std::streamsize>(part.size()));
  }
  std::string out, err;
  EXPECT_EQ(run({"--source", "video:" + cut, "--rate", "0"}, &out, &err), 0) << err;
  EXPECT_NE(out.find("stream ended after"), std::string::npos) << out;
  EXPECT_NE(out.find("of 795 announced frames"), std::string::npos) << out;
}

TEST_F(CameraCli, CorruptImageInAFolderIsCountedAndSkipped) {
  const std::string folder = path("frames");
  fs::create_directories(folder);
  for (int i = 0; i < 4; ++i) {
    cv::imwrite(folder + "/f" + std::to_string(i) + ".png",
                cv::Mat(32, 48, CV_8UC3, cv::Scalar(i * 10, 0, 0)));
  }
  std::ofstream(folder + "/f2.png", std::ios::trunc) << "garbage";
  std::string out, err;
  EXPECT_EQ(run({"--source", "folder:" + folder, "--rate", "0"}, &out, &err), 0) << err;
  EXPECT_NE(out.find("published 3 frames (48x32 bgr8)"), std::string::npos) << out;
  EXPECT_NE(out.find("1 failed to decode"), std::string::npos) << out;
  EXPECT_NE(err.find("f2.png"), std::string::npos) << err;
}

TEST_F(CameraCli, LoopPlaysTheFolderAgain) {
  const std::string folder = path("frames");
  fs::create_directories(folder);
  for (int i = 0; i < 3; ++i) {
    cv::imwrite(folder + "/f" + std::to_string(i) + ".png", cv::Mat(8, 8, CV_8UC1, cv::Scalar(i)));
  }
  std::string out, err;
  EXPECT_EQ(run({"--source", "folder:" + folder, "--rate", "0", "--loop", "--frames", "7"}, &out,
                &err),
            0)
      << err;
  EXPECT_NE(out.find("published 7 frames (8x8 mono8)"), std::string::npos) << out;
  EXPECT_NE(out.find("2 loops"), std::string::npos) << out;
}

}  // namespace
}  // namespace argus::test
