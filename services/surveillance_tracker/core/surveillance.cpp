#include "services/surveillance_tracker/core/surveillance.hpp"

#include <string>

#include "common/core/error.hpp"

namespace argus::surveillance {

namespace {

const SurveillanceParams& validated(const SurveillanceParams& p) {
  validate(p);
  return p;
}

}  // namespace

SurveillanceTracker::SurveillanceTracker(const SurveillanceParams& params)
    : params_(validated(params)), detector_(params_.detector), zones_(params_.zones) {
  if (!params_.ground.image_points_px.empty()) {
    const auto fit = estimation::fit_ground_plane_map(params_.ground.image_points_px, params_.ground.ground_points_m);
    if (fit.status != estimation::Status::kOk) {
      throw usage_error("surveillance params: ground points give no homography: " +
                        std::string(estimation::to_string(fit.status)));
    }
    ground_ = fit.map;
    ground_rms_m_ = fit.rms_ground_error_m;
  }
  tracker_ = std::make_unique<MultiTargetTracker>(params_.tracker, ground_map());
}

const FrameResult& SurveillanceTracker::step(const cv::Mat& bgr_or_grey, int64_t stamp_ns) {
  result_.stamp_ns = stamp_ns;
  result_.frame_index = counters_.frames++;
  result_.events.clear();
  const cv::Size previous_size = detector_.input_size();
  // People the tracker follows are kept in the foreground when they stop (the detector
  // would absorb a still region after background_absorb_frames): the boxes of the confirmed
  // tracks that have moved and have not stood for keep_still_frames, from the previous frame,
  // grown by a tenth (a track on a region that never moves again would keep it for ever).
  keep_.clear();
  for (const Track& t : result_.tracks) {
    if (t.state != TrackState::kConfirmed || t.moving_hits == 0 ||
        t.still_hits >= static_cast<uint32_t>(params_.tracker.keep_still_frames)) {
      continue;
    }
    const double mx = 0.1 * t.box_px.width, my = 0.1 * t.box_px.height;
    keep_.emplace_back(t.box_px.x - mx, t.box_px.y - my, t.box_px.width + 2 * mx, t.box_px.height + 2 * my);
  }
  if (!detector_.detect(bgr_or_grey, result_.blobs, keep_)) {
    ++counters_.rejected_frames;
    result_.frame_ok = false;
    return result_;
  }
  if (previous_size != cv::Size() && previous_size != bgr_or_grey.size()) ++counters_.size_changes;
  result_.frame_ok = true;
  tracker_->update(result_.blobs, stamp_ns, result_.tracks, counters_,
                   {&detector_.mask(), static_cast<double>(params_.detector.downscale), &detector_.current()});
  zones_.update(result_.tracks, stamp_ns, result_.events);
  return result_;
}

}  // namespace argus::surveillance
