#include "services/camera_source/sources/folder_source.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>

#include "common/core/error.hpp"
#include "common/core/log.hpp"

namespace argus::camera {
namespace fs = std::filesystem;

namespace {
bool is_image_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static const char* kExt[] = {".png", ".jpg", ".jpeg", ".bmp", ".tif",
                               ".tiff", ".ppm", ".pgm", ".pnm", ".webp"};
  return std::any_of(std::begin(kExt), std::end(kExt), [&](const char* e) { return ext == e; });
}
}  // namespace

FolderSource::FolderSource(const std::string& folder) : folder_(folder) {
  std::error_code ec;
  if (!fs::is_directory(folder_, ec)) {
    throw usage_error("image folder '" + folder_ + "' does not exist or is not a folder");
  }
  for (const auto& entry : fs::directory_iterator(folder_, ec)) {
    if (entry.is_regular_file() && is_image_file(entry.path())) {
      files_.push_back(entry.path().string());
    }
  }
  if (ec) throw usage_error("image folder '" + folder_ + "' cannot be listed: " + ec.message());
  if (files_.empty()) {
    throw usage_error("image folder '" + folder_ +
                      "' holds no image files (png, jpg, bmp, tif, ppm, pgm, webp)");
  }
  std::sort(files_.begin(), files_.end());
}

ReadResult FolderSource::read(cv::Mat& out) {
  if (next_ >= files_.size()) return ReadResult::kEnd;
  last_file_ = files_[next_++];
  try {
    out = cv::imread(last_file_, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    out.release();
  }
  if (out.empty()) {
    ARGUS_WARN("cannot decode image file '" << last_file_ << "', skipped");
    return ReadResult::kFailed;
  }
  return ReadResult::kFrame;
}

bool FolderSource::rewind() {
  next_ = 0;
  return true;
}

std::string FolderSource::describe() const {
  return "folder " + folder_ + " (" + std::to_string(files_.size()) + " images)";
}

std::optional<int64_t> FolderSource::announced_frames() const {
  return static_cast<int64_t>(files_.size());
}

}  // namespace argus::camera
