#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/core/error.hpp"
#include "services/camera_source/sources/folder_source.hpp"
#include "services/camera_source/sources/source_spec.hpp"
#include "services/camera_source/sources/video_source.hpp"

namespace argus::camera {
namespace {
namespace fs = std::filesystem;

const std::string kVtest = std::string(OPENCV_DATA_DIR) + "/vtest.avi";

class TempDir {
 public:
  TempDir()
      : path_(fs::temp_directory_path() /
              ("argus_sources_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }
  [[nodiscard]] std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

int count_frames(FrameSource& s, int* failed) {
  cv::Mat f;
  int frames = 0;
  *failed = 0;
  for (;;) {
    const ReadResult r = s.read(f);
    if (r == ReadResult::kEnd) break;
    if (r == ReadResult::kFailed) ++*failed;
    else ++frames;
  }
  return frames;
}

TEST(SourceSpec, ParsesEveryKind) {
  EXPECT_EQ(parse_source_spec("video:/a/b.avi").kind, SourceSpec::Kind::kVideo);
  EXPECT_EQ(parse_source_spec("video:/a/b.avi").argument, "/a/b.avi");
  EXPECT_EQ(parse_source_spec("folder:imgs").kind, SourceSpec::Kind::kFolder);
  EXPECT_EQ(parse_source_spec("device:0").kind, SourceSpec::Kind::kDevice);
  EXPECT_EQ(parse_source_spec("synthetic:moving_texture").kind, SourceSpec::Kind::kSynthetic);
  EXPECT_EQ(parse_source_spec("video:C:x").argument, "C:x");  // only the first colon splits
}

TEST(SourceSpec, RejectsMalformedSpecsWithTheAcceptedForms) {
  for (const char* bad : {"vtest.avi", "video:", "camera:1", "device:front", ""}) {
    try {
      (void)parse_source_spec(bad);
      ADD_FAILURE() << "'" << bad << "' accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kUsage);
    }
  }
}

TEST(SourceSpec, UnknownSceneListsTheKnownOnes) {
  try {
    (void)open_source(parse_source_spec("synthetic:mars"), {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("moving_texture"), std::string::npos);
  }
}

TEST(VideoSource, ReadsEveryFrameOfVtest) {
  VideoSource s(kVtest, 25);
  ASSERT_TRUE(s.announced_frames().has_value());
  int failed = 0;
  EXPECT_EQ(count_frames(s, &failed), *s.announced_frames());
  EXPECT_EQ(failed, 0);
  EXPECT_NE(s.describe().find("768x576"), std::string::npos);
}

TEST(VideoSource, RewindStartsAgainWithTheSameFrame) {
  VideoSource s(kVtest, 25);
  cv::Mat a, b;
  ASSERT_EQ(s.read(a), ReadResult::kFrame);
  a = a.clone();
  ASSERT_EQ(s.read(b), ReadResult::kFrame);
  ASSERT_TRUE(s.rewind());
  ASSERT_EQ(s.read(b), ReadResult::kFrame);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(VideoSource, TruncatedFileEndsAfterTheFramesThatDecode) {
  TempDir dir;
  const std::string cut = dir.file("cut.avi");
  {
    std::ifstream in(kVtest, std::ios::binary);
    std::vector<char> half(static_cast<size_t>(fs::file_size(kVtest) / 2));
    in.read(half.data(), static_cast<std::streamsize>(half.size()));
    std::ofstream(cut, std::ios::binary).write(half.data(), static_cast<std::streamsize>(half.size()));
  }
  VideoSource s(cut, 25);
  int failed = 0;
  const int frames = count_frames(s, &failed);
  EXPECT_GT(frames, 100);
  EXPECT_LT(frames, *s.announced_frames());  // the header still announces all 795
}

TEST(VideoSource, MissingOrNonVideoFileIsAUsageError) {
  EXPECT_THROW(VideoSource("/nonexistent.avi", 25), Error);
  TempDir dir;
  std::ofstream(dir.file("text.avi")) << "not a video\n";
  try {
    VideoSource s(dir.file("text.avi"), 25);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kUsage);
  }
}

TEST(FolderSource, ReadsImagesInNameOrderAndSkipsCorruptOnes) {
  TempDir dir;
  cv::imwrite(dir.file("b.png"), cv::Mat(8, 8, CV_8UC3, cv::Scalar(2, 2, 2)));
  cv::imwrite(dir.file("a.png"), cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 1, 1)));
  std::ofstream(dir.file("c.png")) << "corrupt";  // not a PNG
  cv::imwrite(dir.file("d.pgm"), cv::Mat(8, 8, CV_8UC1, cv::Scalar(4)));
  std::ofstream(dir.file("notes.txt")) << "ignored";
  FolderSource s(dir.str());
  EXPECT_EQ(s.announced_frames(), 4);
  cv::Mat f;
  ASSERT_EQ(s.read(f), ReadResult::kFrame);
  EXPECT_EQ(f.at<cv::Vec3b>(0, 0)[0], 1);  // a.png first
  ASSERT_EQ(s.read(f), ReadResult::kFrame);
  EXPECT_EQ(f.at<cv::Vec3b>(0, 0)[0], 2);
  EXPECT_EQ(s.read(f), ReadResult::kFailed);
  EXPECT_NE(s.last_file().find("c.png"), std::string::npos);
  ASSERT_EQ(s.read(f), ReadResult::kFrame);
  EXPECT_EQ(f.channels(), 1);
  EXPECT_EQ(s.read(f), ReadResult::kEnd);
  ASSERT_TRUE(s.rewind());
  EXPECT_EQ(s.read(f), ReadResult::kFrame);
}

TEST(FolderSource, EmptyOrMissingFolderIsAUsageError) {
  TempDir dir;
  EXPECT_THROW(FolderSource s(dir.str()), Error);
  EXPECT_THROW(FolderSource s(dir.file("nope")), Error);
}

}  // namespace
}  // namespace argus::camera
