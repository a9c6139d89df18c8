#pragma once
// Recordings for the tests: make one from a live camera, read one back.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace argus::test {

/// Records `frames` synthetic camera images (width x height, 30 Hz) on `topic` into `file`,
/// with argus-record and argus-camera on a domain of their own. Throws on any failure.
void record_camera(const std::string& file, const std::string& topic, int frames, int width = 320,
                   int height = 240);

/// The CDR payloads of `topic` in `file`, in recorded order.
[[nodiscard]] std::vector<std::vector<uint8_t>> recorded_payloads(const std::string& file,
                                                                  const std::string& topic);

/// What `argus bag info --json FILE` says of a recording: complete or not, and per topic the
/// messages stored and the losses the recorder counted. Throws if the command fails.
struct BagCounts {
  bool complete = false;
  struct Topic {
    int64_t messages = 0, lost = 0;
  };
  std::map<std::string, Topic> topics;
  std::string json;  ///< the command's output, for failure messages
};
[[nodiscard]] BagCounts bag_counts(const std::string& file);

}  // namespace argus::test
