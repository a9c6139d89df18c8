#include "services/surveillance_tracker/core/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace argus::surveillance {

namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }
constexpr double kForbidden = std::numeric_limits<double>::infinity();

Eigen::Vector2d to_eigen(const cv::Point2d& p) { return {p.x, p.y}; }

// A box in input pixels as the mask pixels it covers (scale: input px per mask px), clipped.
cv::Rect mask_rect(const cv::Rect2d& box, double scale, cv::Size mask_size) {
  return cv::Rect(cv::Point(static_cast<int>(std::floor(box.x / scale)), static_cast<int>(std::floor(box.y / scale))),
                  cv::Point(static_cast<int>(std::ceil((box.x + box.width) / scale)),
                            static_cast<int>(std::ceil((box.y + box.height) / scale)))) &
         cv::Rect({0, 0}, mask_size);
}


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
  if (blob.area_px > 0 && blob.moving_px >= params_.motion_min_fraction * blob.area_px) {
    ++t.moving_hits;
    t.still_hits = 0;
  } else {
    ++t.still_hits;
  }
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
      if (t.misses == 0 && t.hits >= static_cast<uint32_t>(params_.confirm_hits) &&
          t.moving_hits >= static_cast<uint32_t>(params_.confirm_motion_hits)) {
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

// Occlusion groups (TrackerParams::group_area_ratio): blobs over at least half of the
// predicted boxes of two or more confirmed tracks, and larger than the largest of them by the
// ratio. group_of_track_[i]: the group blob of track i, -1: none.
void MultiTargetTracker::find_groups(std::span<const vision::Blob> blobs) {
  group_blob_.assign(blobs.size(), 0);
  group_of_track_.assign(slots_.size(), -1);
  if (params_.group_area_ratio <= 0.0) return;
  for (std::size_t j = 0; j < blobs.size(); ++j) {
    const cv::Rect2d box(blobs[j].bounding_box);
    members_.clear();
    double largest = 0.0;
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      const cv::Rect2d& p = predicted_box_[i];
      if (slots_[i].track.state != TrackState::kConfirmed || group_of_track_[i] >= 0 ||
          (p & box).area() < 0.5 * p.area()) {
        continue;
      }
      members_.push_back(static_cast<int>(i));
      largest = std::max(largest, p.area());
    }
    if (members_.size() < 2 || box.area() <= params_.group_area_ratio * largest) continue;
    group_blob_[j] = 1;
    for (const int i : members_) group_of_track_[idx(i)] = static_cast<int>(j);
  }
}

// Track i's part of its group's blob: its predicted box, moved by mean shift onto the
// foreground pixels inside the group (three steps to the centroid of the pixels under the
// box). False without a foreground mask or when too little of it is under the box.
bool MultiTargetTracker::split_from_group(int i, const cv::Rect2d& group, const Foreground& fg, vision::Blob& part) const {
  if (fg.mask == nullptr || fg.mask->empty()) return false;
  const cv::Mat& mask = *fg.mask;
  const double s = fg.scale;
  cv::Rect2d box = predicted_box_[idx(i)];
  double count = 0;
  for (int step = 0; step < 3; ++step) {
    const cv::Rect w = mask_rect(box & group, s, mask.size());
    double sx = 0, sy = 0;
    count = 0;
    for (int y = w.y; y < w.y + w.height; ++y) {
      const uint8_t* m = mask.ptr<uint8_t>(y);
      for (int x = w.x; x < w.x + w.width; ++x) {
        if (!m[x]) continue;
        sx += x;
        sy += y;
        ++count;
      }
    }
    if (count == 0 || count * s * s < 0.1 * box.area()) return false;
    const double cx = (sx / count + 0.5) * s - 0.5, cy = (sy / count + 0.5) * s - 0.5;
    box.x = cx - 0.5 * box.width;
    box.y = cy - 0.5 * box.height;
  }
  const Slot& slot = slots_[idx(i)];
  const Eigen::Vector2d shift = Eigen::Vector2d(box.x, box.y) - Eigen::Vector2d(predicted_box_[idx(i)].x, predicted_box_[idx(i)].y);
  const Eigen::Vector2d c = predicted_[idx(i)] + shift;
  part.centroid_px = {c.x(), c.y()};
  part.bottom_px = {c.x() + slot.bottom_offset_px.x(), c.y() + slot.bottom_offset_px.y()};
  part.bounding_box = cv::Rect(cv::Point(static_cast<int>(std::lround(box.x)), static_cast<int>(std::lround(box.y))),
                               cv::Size(static_cast<int>(std::lround(box.width)), static_cast<int>(std::lround(box.height))));
  part.area_px = static_cast<int>(std::lround(count * s * s));
  part.moving_px = part.area_px;
  return true;
}

// The measurements the assignment sees: every blob, except that the fragments lying inside
// exactly one confirmed track's predicted box are joined into one (TrackerParams::
// merge_inside_fraction). Groups are measurements flagged as such.
void MultiTargetTracker::merge_fragments(std::span<const vision::Blob> blobs) {
  measurements_.clear();
  claim_.assign(blobs.size(), -1);
  if (params_.merge_inside_fraction > 0.0) {
    const double m = params_.fragment_margin_px;
    for (std::size_t j = 0; j < blobs.size(); ++j) {
      if (group_blob_[j]) continue;
      const cv::Rect2d box(blobs[j].bounding_box);
      int owner = -1, owners = 0;
      for (std::size_t i = 0; i < slots_.size(); ++i) {
        if (slots_[i].track.state != TrackState::kConfirmed) continue;
        const cv::Rect2d& p = predicted_box_[i];
        const cv::Rect2d grown(p.x - m, p.y - m, p.width + 2 * m, p.height + 2 * m);
        if ((box & grown).area() >= params_.merge_inside_fraction * box.area()) {
          owner = static_cast<int>(i);
          ++owners;
        }
      }
      if (owners == 1) claim_[j] = owner;
    }
  }
  // One measurement per track's claimed blobs (in blob order, so the first is where it
  // starts), then every unclaimed blob.
  std::vector<int> first_of_track(slots_.size(), -1);
  for (std::size_t j = 0; j < blobs.size(); ++j) {
    const int owner = claim_[j];
    if (owner >= 0 && first_of_track[idx(owner)] >= 0) {
      Measurement& z = measurements_[idx(first_of_track[idx(owner)])];
      // Not beyond a quarter more than the track's predicted box: fragments of the person,
      // not a neighbour's (the box can still grow by a quarter a frame, as a person walking
      // in from the border does).
      const cv::Rect2d u = cv::Rect2d(z.blob.bounding_box | blobs[j].bounding_box);
      if (u.area() <= 1.25 * predicted_box_[idx(owner)].area()) {
        vision::fold_into(z.blob, blobs[j]);
        z.parts.push_back(static_cast<int>(j));
        continue;
      }
      claim_[j] = -1;
    }
    if (claim_[j] >= 0) first_of_track[idx(owner)] = static_cast<int>(measurements_.size());
    measurements_.push_back({blobs[j], static_cast<int>(j), {static_cast<int>(j)}, group_blob_[j] != 0});
  }
}

void MultiTargetTracker::hold_in_group(Slot& s, const cv::Rect2d& group, double dt_s) {
  s.image.coast(dt_s);
  // People who meet slow down and stand: the prediction must not carry them out of the group.
  Eigen::Vector2d p = s.image.position();
  p.x() = std::clamp(p.x(), group.x, group.x + group.width);
  p.y() = std::clamp(p.y(), group.y, group.y + group.height);
  s.image.initialise(p, s.image.velocity() * params_.group_velocity_decay);
  Track& t = s.track;
  t.centroid_px = s.image.position();
  t.velocity_px_per_s = s.image.velocity();
  t.bottom_px = t.centroid_px + s.bottom_offset_px;
  t.box_px.x = t.centroid_px.x() + s.box_offset_px.x();
  t.box_px.y = t.centroid_px.y() + s.box_offset_px.y();
  t.blob_index = -1;
  t.in_group = true;
  update_ground(s, dt_s, false);
}

// Grey-level histogram of the foreground pixels under `box` (input px), normalised to sum 1.
// False without a mask and image, or with fewer than 8 such pixels.
bool MultiTargetTracker::histogram(const cv::Rect2d& box, const Foreground& fg, Appearance& out) {
  out.fill(0.0F);
  if (fg.mask == nullptr || fg.grey == nullptr || fg.mask->size() != fg.grey->size()) return false;
  const double s = fg.scale;
  const cv::Rect w = mask_rect(box, s, fg.mask->size());
  int n = 0;
  for (int y = w.y; y < w.y + w.height; ++y) {
    const uint8_t* m = fg.mask->ptr<uint8_t>(y);
    const uint8_t* g = fg.grey->ptr<uint8_t>(y);
    for (int x = w.x; x < w.x + w.width; ++x) {
      if (!m[x]) continue;
      out[g[x] * kAppearanceBins / 256] += 1.0F;
      ++n;
    }
  }
  if (n < 8) return false;
  for (float& v : out) v /= static_cast<float>(n);
  return true;
}

double MultiTargetTracker::bhattacharyya(const Appearance& a, const Appearance& b) {
  double bc = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) bc += std::sqrt(static_cast<double>(a[k]) * static_cast<double>(b[k]));
  return std::min(1.0, bc);
}

// A running mean (one tenth per frame): a person's look changes slowly (light, pose).
void MultiTargetTracker::learn_appearance(Slot& s, const Appearance& a) {
  if (!s.has_appearance) {
    s.appearance = a;
    s.has_appearance = true;
    return;
  }
  for (std::size_t k = 0; k < a.size(); ++k) s.appearance[k] += 0.1F * (a[k] - s.appearance[k]);
}

void MultiTargetTracker::update(std::span<const vision::Blob> blobs, int64_t stamp_ns, std::vector<Track>& tracks,
                                Counters& counters, const Foreground& foreground) {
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

  const int n_tracks = static_cast<int>(slots_.size());
  const int n_blobs = static_cast<int>(blobs.size());
  predicted_.resize(idx(n_tracks));
  predicted_box_.resize(idx(n_tracks));
  for (int i = 0; i < n_tracks; ++i) {
    const Slot& s = slots_[idx(i)];
    const Eigen::Vector2d p = s.image.predict_position(dt_s);
    predicted_[idx(i)] = p;
    predicted_box_[idx(i)] = cv::Rect2d(p.x() + s.box_offset_px.x(), p.y() + s.box_offset_px.y(), s.track.box_px.width,
                                        s.track.box_px.height);
  }
  find_groups(blobs);
  merge_fragments(blobs);
  if (params_.appearance_weight > 0.0) {
    for (Measurement& z : measurements_) {
      if (!z.group) z.has_appearance = histogram(cv::Rect2d(z.blob.bounding_box), foreground, z.appearance);
    }
  }

  // Gated cost matrix: distance [px] from each track's predicted centroid to each
  // measurement's. A group's blob is no measurement of the tracks inside it.
  const int n_meas = static_cast<int>(measurements_.size());
  cost_.resize(idx(n_tracks) * idx(n_meas));
  for (int i = 0; i < n_tracks; ++i) {
    for (int m = 0; m < n_meas; ++m) {
      const Measurement& z = measurements_[idx(m)];
      double d = (to_eigen(z.blob.centroid_px) - predicted_[idx(i)]).norm();
      if (d > params_.gate_px) {
        cost_[idx(i) * idx(n_meas) + idx(m)] = kForbidden;
        continue;
      }
      // Appearance: who is who when two people part or cross (grey-level histograms).
      const Slot& sl = slots_[idx(i)];
      if (params_.appearance_weight > 0.0 && sl.has_appearance && z.has_appearance) {
        d += params_.appearance_weight * params_.gate_px * (1.0 - bhattacharyya(sl.appearance, z.appearance));
      }
      // A group's blob is nobody's measurement: not its members', and not a track beside it
      // (which would take the group's box and break the group up the next frame).
      const bool grouped = z.group && (group_of_track_[idx(i)] == z.blob_index ||
                                       (predicted_box_[idx(i)] & cv::Rect2d(z.blob.bounding_box)).area() > 0.0);
      cost_[idx(i) * idx(n_meas) + idx(m)] = grouped ? kForbidden : d;
    }
  }
  solver_.solve(cost_, n_tracks, n_meas, track_to_blob_);

  blob_used_.assign(idx(n_blobs), 0);
  for (int m = 0; m < n_meas; ++m) {
    if (measurements_[idx(m)].group) blob_used_[idx(measurements_[idx(m)].blob_index)] = 1;  // no births in a group
  }
  for (int i = 0; i < n_tracks; ++i) {
    Slot& s = slots_[idx(i)];
    const int m = track_to_blob_[idx(i)];
    s.track.in_group = false;
    if (m >= 0) {
      const Measurement& z = measurements_[idx(m)];
      correct(s, z.blob, z.blob_index, dt_s);
      if (z.has_appearance) {
        learn_appearance(s, z.appearance);
      }
      for (const int j : z.parts) blob_used_[idx(j)] = 1;
    } else if (const int g = group_of_track_[idx(i)]; g >= 0) {
      const cv::Rect2d group(blobs[idx(g)].bounding_box);
      vision::Blob part;
      if (split_from_group(i, group, foreground, part)) {
        correct(s, part, g, dt_s);
        s.track.in_group = true;
      } else {
        hold_in_group(s, group, dt_s);
      }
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
    if (params_.appearance_weight > 0.0) {
      Appearance a{};
      if (histogram(cv::Rect2d(blobs[idx(j)].bounding_box), foreground, a)) learn_appearance(s, a);
    }
    advance_state(s, counters);  // confirm_hits == 1 (and confirm_motion_hits <= 1) confirms at birth
    slots_.push_back(std::move(s));
    ++counters.tracks_created;
  }

  tracks.clear();
  for (const Slot& s : slots_) tracks.push_back(s.track);
}

}  // namespace argus::surveillance
