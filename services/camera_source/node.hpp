#pragma once
// argus-camera's DDS node: reads frames from a FrameSource, formats them, and publishes Image
// and CameraInfo with one stamp and sequence, paced at the configured rate.

#include <memory>

#include "argus/msg/headPubSubTypes.h"
#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/truthPubSubTypes.h"
#include "argus/msg/vehiclePubSubTypes.h"
#include "camera_source.pb.h"
#include "common/app/shutdown.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/step_reporter.hpp"
#include "common/dds/writer.hpp"
#include "services/camera_source/core/eye_optics.hpp"
#include "services/camera_source/core/frame_format.hpp"
#include "services/camera_source/core/intrinsics.hpp"
#include "services/camera_source/core/world_view.hpp"
#include "services/camera_source/sources/frame_source.hpp"
#include "services/camera_source/sources/source_spec.hpp"

namespace argus::camera {

/// What a run did; printed as the summary line.
struct RunSummary {
  uint64_t published = 0;       ///< frames published
  uint64_t failed = 0;          ///< frames that failed to decode or convert (skipped)
  uint64_t late = 0;            ///< frames published more than one period after their slot
  uint64_t loops = 0;           ///< times the source started again (--loop)
  uint64_t clock_steps = 0;     ///< steps of the wall clock under the REALTIME stamps
  std::optional<int64_t> announced;  ///< frames the source announced, if it did
  bool ended_by_signal = false;
  double elapsed_s = 0;
  std::string last_format;      ///< "768x576 bgr8"
};

/// What paces a synthetic world camera: nothing (a FrameSource at rate_hz), the vehicle state
/// (city_forward), the head state rendered through the eyes (stereo_head), or the head state
/// as the clock of a fixed camera (plaza_wide with clock_head_state_topic).
enum class DrivenBy { kNone, kVehicleState, kHeadEyes, kHeadClock };
[[nodiscard]] DrivenBy driven_by(const config::CameraSourceConfig& cfg);


/// The CameraInfo topic: the config's, else the image topic's sibling ".../camera_info".
[[nodiscard]] std::string camera_info_topic_for(const config::CameraSourceConfig& cfg);

/// Core parameters from the config message (the one place the mapping lives).
[[nodiscard]] SourceParams source_params(const config::CameraSourceConfig& cfg);
[[nodiscard]] FrameFormat frame_format(const config::CameraSourceConfig& cfg);
[[nodiscard]] IntrinsicsParams intrinsics_params(const config::CameraSourceConfig& cfg);

/// The summary line printed at the end of a run.
[[nodiscard]] std::string format_summary(const std::string& binary, const RunSummary& s);

class CameraNode {
 public:
  CameraNode(const config::CameraSourceConfig& cfg, uint32_t domain_id,
             app::ShutdownSignal& shutdown);
  /// Publishes until the source ends, max_frames, or a stop signal.
  RunSummary run();

 private:
  /// Publishes the Image + CameraInfo pair of eye 0 (the only camera, or the left eye) or 1
  /// (the right eye) with sequence seq_; returns how many of the two were written. `pinhole`:
  /// intrinsics of this frame (an eye's zoom), else those of the config.
  uint32_t publish(const cv::Mat& frame, const std::string& encoding, int64_t stamp_ns, int eye = 0,
                   const world::PinholeCamera* pinhole = nullptr);
  /// synthetic:city_forward and synthetic:stereo_head: one frame (pair) per vehicle (head)
  /// state, stamped with it; StepDone in lockstep.
  RunSummary run_driven();
  /// The next driving state: its stamp and sequence, and the world pose and intrinsics of
  /// each view to render (one, or the two eyes). False when none came within 100 ms.
  struct DrivenViews {
    int64_t stamp_ns = 0;
    uint64_t seq = 0;
    int count = 0;
    Eigen::Isometry3d T_world_camera[2];
    world::PinholeCamera pinhole[2];
    EyeLens lens;  ///< the eyes' lens settings (stereo_head)
  };
  bool next_driven(DrivenViews& v);
  /// Ground truth of world scenes for the frame just published: truth/people, truth/target
  /// (a FrameSource's last frame, or the driven world at t_s). Returns the messages written.
  uint32_t publish_truth(int64_t stamp_ns, double t_s);

  config::CameraSourceConfig cfg_;
  app::ShutdownSignal& shutdown_;
  DrivenBy driven_by_;
  std::unique_ptr<FrameSource> source_;  // null when driven by vehicle states
  std::unique_ptr<WorldView> driven_;     // synthetic:city_forward
  std::unique_ptr<EyeRenderer> eyes_;     // synthetic:stereo_head: the eyes' lens and exposure
  FrameFormat format_;
  IntrinsicsParams intrinsics_;
  dds::Participant participant_;
  dds::StatusPublisher status_;
  dds::Writer<msg::ImagePubSubType> image_writer_;
  dds::Writer<msg::CameraInfoPubSubType> info_writer_;
  dds::StepReporter steps_;
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> state_reader_;  // city_forward
  std::unique_ptr<dds::Reader<msg::HeadStatePubSubType>> head_reader_;      // stereo_head
  std::unique_ptr<dds::Writer<msg::ImagePubSubType>> right_image_writer_;   // stereo_head
  std::unique_ptr<dds::Writer<msg::CameraInfoPubSubType>> right_info_writer_;
  msg::CameraInfo right_info_msg_;
  std::unique_ptr<dds::Writer<msg::TargetTruthPubSubType>> target_writer_;  // world target_id
  msg::TargetTruth target_msg_;
  std::unique_ptr<dds::Writer<msg::PeopleTruthPubSubType>> people_writer_;  // world sources only
  std::vector<PersonState> people_;
  std::vector<world::MoverState> movers_;
  msg::PeopleTruth people_msg_;
  msg::Image image_msg_;      // reused every frame: the data buffer keeps its capacity
  msg::CameraInfo info_msg_;
  uint64_t seq_ = 0;
  time::WallClock wall_clock_;  ///< REALTIME stamps, watched for steps
};

}  // namespace argus::camera
