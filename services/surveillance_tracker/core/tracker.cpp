#include "services/surveillance_tracker/core/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace argus::surveillance {

namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }
constexpr double kForbidden = std::numeric_limits<double>::infinity();

Eigen::Vector2d to_eigen(const cv::Point2d& p) { return {p.x, p.y}; }

}  // namespace

MultiTargetTracker::MultiTargetTracker(const TrackerParams& params, const estimation::GroundPlaneMap* ground)
    : params_(params), ground_(ground) {
  validate(params_);
  // Construct once so that bad gains throw here, not on the first blob.
  (void)estimation::AlphaBetaFilter(params_.image_filter);
  (void)estimation::AlphaBetaFilter(params_.ground_filter);
}

void MultiTargetTracker::update_ground(Slot& s, double dt_s, bool measured) {
  if (ground_ == nullptr) return;
  std::optional<Eigen::Vector2d> g;
  if (measured) g = ground_->image_to_ground(s.track.bottom_px);
  if (g) {
    s.ground.update(dt_s, *g);
  } else if (s.ground.initialised()) {
    s.ground.coast(dt_s);  // no foot point on the ground (above the horizon): predict
  }
  s.track.has_ground = s.ground.initialised();
  if (s.track.has_ground) {
    s.track.ground_m = s.ground.position();
    s.track.ground_velocity_mps = s.ground.velocity();
  }
}

void MultiTargetTracker::correct(Slot& s, const vision::Blob& blob, int blob_index, double dt_s) {
  const Eigen::Vector2d z = to_eigen(blob.centroid_px);
  s.image.update(dt_s, z);
  s.bottom_offset_px = to_eigen(blob.bottom_px) - z;
  s.box_offset_px = Eigen::Vector2d(blob.bounding_box.x, blob.bounding_box.y) - z;
  Track& t = s.track;
  t.centroid_px = s.image.position();
  t.velocity_px_per_s = s.image.velocity();
  // The measured foot point, not the filtered centroid plus offset: the ground filter smooths.
  t.bottom_px = to_eigen(blob.bottom_px);
  t.box_px = cv::Rect2d(blob.bounding_box);
  ++t.hits;
  t.misses = 0;
  t.blob_index = blob_index;
  update_ground(s, dt_s, true);
}

void MultiTargetTracker::coast(Slot& s, double dt_s) {
  s.image.coast(dt_s);
  Track& t = s.track;
  t.centroid_px = s.image.position();
  t.bottom_px = t.centroid_px + s.bottom_offset_px;
  t.box_px.x = t.centroid_px.x() + s.box_offset_px.x();
  t.box_px.y = t.centroid_px.y() + s.box_offset_px.y();
  ++t.misses;
  t.blob_index = -1;
  update_ground(s, dt_s, false);
}

void MultiTargetTracker::advance_state(Slot& s, Counters& counters) const {
  Track& t = s.track;
  switch (t.state) {
    case TrackState::kTentative:
      if (t.misses == 0 && t.hits >= static_cast<uint32_t>(params_.confirm_hits)) {
        t.state = TrackState::kConfirmed;
        ++counters.tracks_confirmed;
      }
      break;
    case TrackState::kConfirmed:
      if (t.misses >= static_cast<uint32_t>(params_.lost_after_misses)) t.state = TrackState::kLost;
      break;
    case TrackState::kLost:
      if (t.misses == 0) t.state = TrackState::kConfirmed;  // re-acquired, same id
      break;
  }
}

bool MultiTargetTracker::is_fragment(const vision::Blob& blob) const {
  if (!params_.suppress_fragment_births) return false;
  const double m = params_.fragment_margin_px;
  for (const Slot& s : slots_) {
    if (s.track.state != TrackState::kConfirmed) continue;
    const cv::Rect2d& b = s.track.box_px;
    const double x = blob.centroid_px.x, y = blob.centroid_px.y;
    if (x >= b.x - m && x <= b.x + b.width + m && y >= b.y - m && y <= b.y + b.height + m) return true;
  }
  return false;
}

void MultiTargetTracker::update(std::span<const vision::Blob> blobs, int64_t stamp_ns, std::vector<Track>& tracks,
                                Counters& counters) {
  double dt_s = 0.0;
  if (last_stamp_ns_) {
    if (stamp_ns > *last_stamp_ns_) {
      dt_s = static_cast<double>(stamp_ns - *last_stamp_ns_) * 1e-9;
      if (dt_s > params_.max_stamp_gap_s) {
        ++counters.stamp_gaps;
        dt_s = 0.0;
      }
    } else {
      ++counters.non_increasing_stamps;
    }
  }
  // The reference follows every stamp, also one that went back: frames of one camera come in
  // order, so a stamp that goes back is the clock (wall clock stepped back, a looped replay),
  // and the next frame's dt is a frame period again instead of zero until the old time.
  last_stamp_ns_ = stamp_ns;

  // Gated cost matrix: distance [px] from each track's predicted centroid to each blob's.
  const int n_tracks = static_cast<int>(slots_.size());
  const int n_blobs = static_cast<int>(blobs.size());
  cost_.resize(idx(n_tracks) * idx(n_blobs));
  for (int i = 0; i < n_tracks; ++i) {
    const Eigen::Vector2d p = slots_[idx(i)].image.predict_position(dt_s);
    for (int j = 0; j < n_blobs; ++j) {
      const double d = (to_eigen(blobs[idx(j)].centroid_px) - p).norm();
      cost_[idx(i) * idx(n_blobs) + idx(j)] = d <= params_.gate_px ? d : kForbidden;
    }
  }
  solver_.solve(cost_, n_tracks, n_blobs, track_to_blob_);

  blob_used_.assign(idx(n_blobs), 0);
  for (int i = 0; i < n_tracks; ++i) {
    Slot& s = slots_[idx(i)];
    const int j = track_to_blob_[idx(i)];
    if (j >= 0) {
      correct(s, blobs[idx(j)], j, dt_s);
      blob_used_[idx(j)] = 1;
    } else {
      coast(s, dt_s);
    }
    ++s.track.age_frames;
    advance_state(s, counters);
  }

  // Delete what has missed too long (erase keeps id order).
  const auto dead = [&](const Slot& s) {
    const auto limit = s.track.state == TrackState::kTentative ? params_.tentative_max_misses
                                                               : params_.delete_after_misses;
    return s.track.misses >= static_cast<uint32_t>(limit);
  };
  const auto old_size = slots_.size();
  slots_.erase(std::remove_if(slots_.begin(), slots_.end(), dead), slots_.end());
  counters.tracks_deleted += old_size - slots_.size();

  // Births: blobs no track took, unless they are fragments of a confirmed target.
  for (int j = 0; j < n_blobs; ++j) {
    if (blob_used_[idx(j)] || is_fragment(blobs[idx(j)])) continue;
    Slot s{Track{}, estimation::AlphaBetaFilter(params_.image_filter),
           estimation::AlphaBetaFilter(params_.ground_filter), {}, {}};
    s.track.id = next_id_++;
    correct(s, blobs[idx(j)], j, 0.0);
    advance_state(s, counters);  // confirm_hits == 1 confirms at birth
    slots_.push_back(std::move(s));
    ++counters.tracks_created;
  }

  tracks.clear();
  for (const Slot& s : slots_) tracks.push_back(s.track);
}

}  // namespace argus::surveillance
