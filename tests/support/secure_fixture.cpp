#include "tests/support/secure_fixture.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/support/process.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {

using namespace std::chrono_literals;

void make_keystore(const std::vector<std::string>& args) {
  std::vector<std::string> a{std::string(ARGUS_SOURCE_DIR) + "/deploy/security/make_keystore.sh"};
  a.insert(a.end(), args.begin(), args.end());
  Process p("/bin/bash", a);
  EXPECT_EQ(p.wait(120s), 0) << p.out() << p.err();
}

std::string marker_image_folder(int width, int height, int channels) {
  const std::string dir = temp_dir("argus_marker_images");
  cv::Mat img(height, width, channels == 1 ? CV_8UC1 : CV_8UC3);
  const size_t bytes = img.total() * img.elemSize();
  for (size_t i = 0; i < bytes; ++i) img.data[i] = static_cast<uint8_t>(kLeakMarker[i % kLeakMarker.size()]);
  EXPECT_TRUE(cv::imwrite(dir + "/frame_000.png", img));
  return dir;
}

std::map<std::string, std::string> secure_env(const std::string& keystore, const std::string& identity) {
  return {{"ARGUS_SECURITY_KEYSTORE", keystore}, {"ARGUS_SECURITY_IDENTITY", identity}};
}

}  // namespace argus::test
