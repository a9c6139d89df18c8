// The C++ side of the recording-reading benchmark (tests/bench/python_reader_bench.py runs it
// beside the Python module, in the same run):
//   recording_read_bench make FILE --megabytes N   an image recording: vtest.avi frames as rgb8
//                                                  768x576 Images, zstd chunks like argus-record's
//   recording_read_bench read FILE                 every message through RecordingReader, each
//                                                  image's pixels located by the same CDR walk the
//                                                  Python module uses; prints messages/s and MB/s
#include <CLI/CLI.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "argus/msg/sensorPubSubTypes.h"
#include "common/core/install_paths.hpp"
#include "common/idl/cdr_walk.hpp"
#include "common/record/mcap_writer.hpp"
#include "common/record/recording_reader.hpp"
#include "tests/support/cdr.hpp"

namespace {
using namespace argus;

// Finds the one byte sequence of a message (an Image's pixels) without building anything else.
struct PixelFinder {
  using Value = int;
  std::span<const uint8_t> pixels;
  template <typename T>
  Value scalar(T /*v*/) {
    return 0;
  }
  Value string(std::string_view /*s*/) { return 0; }
  Value enumerator(const idl::Type& /*e*/, uint32_t /*v*/) { return 0; }
  Value bytes(const idl::Type& /*element*/, std::span<const uint8_t> run) {
    if (run.size() > pixels.size()) pixels = run;
    return 0;
  }
  Value list(size_t /*n*/) { return 0; }
  void push(Value& /*l*/, Value&& /*item*/) {}
  Value object(const idl::Type& /*t*/) { return 0; }
  void set(Value& /*o*/, const std::string& /*name*/, Value&& /*v*/) {}
};

int make(const std::string& file, double megabytes) {
  cv::VideoCapture video(std::string(OPENCV_DATA_DIR) + "/vtest.avi");
  if (!video.isOpened()) {
    std::cerr << "cannot open vtest.avi (install opencv-doc)\n";
    return 1;
  }
  idl::TypeRegistry registry;
  registry.load_folder(paths::idl_dir());
  const std::string schema = registry.schema_text("argus::msg::Image");
  record::McapWriter w(file, record::WriterOptions{});
  const uint16_t s = w.add_schema("argus::msg::Image", "omgidl",
                                  {reinterpret_cast<const uint8_t*>(schema.data()), schema.size()});
  const uint16_t ch = w.add_channel(s, "camera/image", "cdr", {{"dds_type", "argus::msg::Image"}});
  msg::Image image;
  cv::Mat frame, rgb;
  uint32_t seq = 0;
  while (static_cast<double>(w.stats().bytes_written) < megabytes * 1e6) {
    if (!video.read(frame)) {
      video.set(cv::CAP_PROP_POS_FRAMES, 0);
      continue;
    }
    cv::cvtColor(frame, rgb, cv::COLOR_BGR2RGB);
    image.header().stamp_ns(static_cast<int64_t>(seq) * 33'333'333);
    image.header().seq(seq);
    image.width_px(static_cast<uint32_t>(rgb.cols));
    image.height_px(static_cast<uint32_t>(rgb.rows));
    image.encoding("rgb8");
    image.step_bytes(static_cast<uint32_t>(rgb.step));
    image.data().assign(rgb.data, rgb.data + rgb.total() * rgb.elemSize());
    const auto bytes = test::serialize_sample<msg::ImagePubSubType>(image);
    const auto t = static_cast<uint64_t>(image.header().stamp_ns());
    w.write(ch, seq++, t, t, bytes);
  }
  w.close();
  std::printf("wrote %s: %u images, %.0f MB\n", file.c_str(), seq, static_cast<double>(w.stats().bytes_written) / 1e6);
  return 0;
}

int read(const std::string& file) {
  const auto t0 = std::chrono::steady_clock::now();
  record::RecordingReader reader(file);
  record::RecordedMessage m;
  uint64_t messages = 0, bytes = 0, checksum = 0;
  while (reader.next(m)) {
    if (!m.topic->model) continue;
    idl::CdrReader cdr = idl::CdrReader::of_payload(m.data);
    PixelFinder finder;
    (void)idl::walk_cdr(*m.topic->model, cdr, finder);
    if (!finder.pixels.empty()) checksum += finder.pixels[finder.pixels.size() / 2];  // touch them
    ++messages;
    bytes += m.data.size();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // One line a script reads: messages, payload MB, seconds, messages/s, MB/s.
  std::printf("cpp messages %llu mb %.1f s %.3f msg_per_s %.1f mb_per_s %.1f (checksum %llu)\n",
              static_cast<unsigned long long>(messages), static_cast<double>(bytes) / 1e6, s,
              static_cast<double>(messages) / s, static_cast<double>(bytes) / 1e6 / s,
              static_cast<unsigned long long>(checksum));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("The C++ side of the recording-reading benchmark (see python_reader_bench.py)");
  app.require_subcommand(1);
  std::string file;
  double megabytes = 1024;
  auto* mk = app.add_subcommand("make", "Write an image recording of about --megabytes MB");
  mk->add_option("file", file, "Recording to write")->required();
  mk->add_option("--megabytes", megabytes, "Size of the recording [MB]")->capture_default_str();
  auto* rd = app.add_subcommand("read", "Read every message; print messages/s and MB/s");
  rd->add_option("file", file, "Recording to read")->required()->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  return mk->parsed() ? make(file, megabytes) : read(file);
}
