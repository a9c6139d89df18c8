// Life cycle, ids, gating and global assignment of the α-β multi-target tracker on blobs
// given directly (no images).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <vector>

#include "common/core/error.hpp"
#include "services/surveillance_tracker/core/tracker.hpp"

namespace argus::surveillance {
namespace {

constexpr int64_t kPeriodNs = 100'000'000;  // 10 Hz

// A moving object's blob (its pixels changed since the frame before: Blob::moving_px).
vision::Blob blob(double cx, double cy, int w = 10, int h = 30) {
  vision::Blob b;
  b.area_px = w * h;
  b.moving_px = b.area_px / 4;
  b.centroid_px = {cx, cy};
  b.bounding_box = {static_cast<int>(cx) - w / 2, static_cast<int>(cy) - h / 2, w, h};
  b.bottom_px = {cx, cy + h / 2.0};
  return b;
}

TrackerParams test_params() {
  TrackerParams p;
  p.confirm_hits = 3;
  p.tentative_max_misses = 2;
  p.lost_after_misses = 3;
  p.delete_after_misses = 6;
  p.gate_px = 40;
  return p;
}

struct Harness {
  explicit Harness(const TrackerParams& p = test_params()) : tracker(p, nullptr) {}
  const std::vector<Track>& step(const std::vector<vision::Blob>& blobs) {
    tracker.update(blobs, stamp, tracks, counters);
    stamp += kPeriodNs;
    return tracks;
  }
  MultiTargetTracker tracker;
  std::vector<Track> tracks;
  Counters counters;
  int64_t stamp = 0;
};

TEST(Tracker, TentativeThenConfirmedAfterNHits) {
  Harness h;
  for (int k = 0; k < 2; ++k) {
    const auto& t = h.step({blob(100 + k, 100)});
    ASSERT_EQ(t.size(), 1u);
    EXPECT_EQ(t[0].state, TrackState::kTentative);
    EXPECT_EQ(t[0].id, 1u);
  }
  const auto& t = h.step({blob(102, 100)});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].state, TrackState::kConfirmed);
  EXPECT_EQ(t[0].hits, 3u);
  EXPECT_EQ(t[0].id, 1u);
}

TEST(Tracker, VelocityConvergesOnConstantVelocity) {
  Harness h;
  for (int k = 0; k < 40; ++k) h.step({blob(100 + 3.0 * k, 200 - 1.0 * k)});  // 30, -10 px/s
  ASSERT_EQ(h.tracks.size(), 1u);
  EXPECT_NEAR(h.tracks[0].velocity_px_per_s.x(), 30.0, 0.5);
  EXPECT_NEAR(h.tracks[0].velocity_px_per_s.y(), -10.0, 0.5);
  EXPECT_NEAR(h.tracks[0].centroid_px.x(), 100 + 3.0 * 39, 0.5);
}

TEST(Tracker, ConfirmedBecomesLostAfterMMissesThenIsDeleted) {
  Harness h;
  for (int k = 0; k < 20; ++k) h.step({blob(100 + 2.0 * k, 100)});
  ASSERT_EQ(h.tracks[0].state, TrackState::kConfirmed);
  for (int miss = 1; miss <= 5; ++miss) {
    const auto& t = h.step({});
    ASSERT_EQ(t.size(), 1u) << "miss " << miss;
    EXPECT_EQ(t[0].misses, static_cast<uint32_t>(miss));
    EXPECT_EQ(t[0].state, miss < 3 ? TrackState::kConfirmed : TrackState::kLost) << "miss " << miss;
    EXPECT_EQ(t[0].blob_index, -1);
  }
  // Coasting keeps the velocity: 20 px/s for 0.5 s more after x = 138.
  EXPECT_NEAR(h.tracks[0].centroid_px.x(), 148.0, 1.5);
  EXPECT_TRUE(h.step({}).empty());  // 6th miss: deleted
  EXPECT_EQ(h.counters.tracks_deleted, 1u);
}

TEST(Tracker, LostTrackReacquiredKeepsItsId) {
  Harness h;
  for (int k = 0; k < 5; ++k) h.step({blob(100 + 2.0 * k, 100)});
  for (int k = 0; k < 4; ++k) h.step({});
  ASSERT_EQ(h.tracks[0].state, TrackState::kLost);
  const auto& t = h.step({blob(118, 100)});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].id, 1u);
  EXPECT_EQ(t[0].state, TrackState::kConfirmed);
  EXPECT_EQ(t[0].misses, 0u);
}

TEST(Tracker, SpuriousBlobDiesTentativeAndIdsAreNeverReused) {
  Harness h;
  h.step({blob(50, 50)});
  h.step({});
  EXPECT_TRUE(h.step({}).empty());  // tentative, 2 misses: gone
  const auto& t = h.step({blob(50, 50)});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].id, 2u);
}

TEST(Tracker, AssignmentIsGlobalNotGreedy) {
  // Two still, confirmed tracks at x = 100 (id 1) and 130 (id 2). Blobs at 110 and 80:
  // greedy in track order gives 1→110 (10) and 2→80 (50); the global optimum is 1→80 (20)
  // and 2→110 (20).
  TrackerParams p = test_params();
  p.gate_px = 60;
  p.suppress_fragment_births = false;
  Harness h(p);
  for (int k = 0; k < 4; ++k) h.step({blob(100, 100), blob(130, 100)});
  ASSERT_EQ(h.tracks.size(), 2u);
  const auto& t = h.step({blob(110, 100), blob(80, 100)});
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].id, 1u);
  EXPECT_EQ(t[0].blob_index, 1);  // the blob at 80
  EXPECT_EQ(t[1].blob_index, 0);  // the blob at 110
}

TEST(Tracker, BlobOutsideTheGateStartsANewTrack) {
  Harness h;
  for (int k = 0; k < 4; ++k) h.step({blob(100, 100)});
  const auto& t = h.step({blob(300, 100)});
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].id, 1u);
  EXPECT_EQ(t[0].misses, 1u);
  EXPECT_EQ(t[1].id, 2u);
  EXPECT_EQ(t[1].state, TrackState::kTentative);
}

TEST(Tracker, FragmentInsideAConfirmedTargetStartsNoTrack) {
  Harness h;
  for (int k = 0; k < 4; ++k) h.step({blob(100, 100, 20, 60)});
  // The target splits: its body is matched, a small part (its head) is left over inside its box.
  const auto& t = h.step({blob(100, 105, 20, 50), blob(101, 84, 6, 6)});
  EXPECT_EQ(t.size(), 1u);
}

TEST(Tracker, FragmentsInsideAConfirmedTargetAreOneMeasurement) {
  Harness h;
  for (int k = 0; k < 4; ++k) h.step({blob(100, 100, 20, 60)});
  // The coat matches the scene: only the head and the legs are seen, apart.
  const auto& t = h.step({blob(100, 80, 12, 16), blob(100, 118, 18, 24)});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].misses, 0u);
  EXPECT_NEAR(t[0].box_px.y, 72, 1.0);       // the head's top ...
  EXPECT_NEAR(t[0].box_px.height, 58, 1.0);  // ... to the legs' bottom: the whole person
  EXPECT_NEAR(t[0].bottom_px.y(), 130, 1.0);
}

TEST(Tracker, AStillBlobIsNeverConfirmed) {
  // The background where someone stood (a ghost) or a thing put down: its pixels do not
  // change, and it makes no confirmed track however long it stays.
  Harness h;
  vision::Blob ghost = blob(100, 100, 20, 60);
  ghost.moving_px = 0;
  for (int k = 0; k < 20; ++k) {
    const auto& t = h.step({ghost});
    ASSERT_EQ(t.size(), 1u);
    EXPECT_EQ(t[0].state, TrackState::kTentative) << "frame " << k;
  }
  EXPECT_EQ(h.counters.tracks_confirmed, 0u);
}

TEST(Tracker, TwoPeopleInOneBlobKeepTheirIdsThroughTheMeeting) {
  // Two confirmed walkers approach at 4 px a frame (at x = 88 and 172 after 8 frames), are
  // seen as one blob over both for 6 frames (no foreground mask: each is predicted inside
  // it), and part again, 20 px apart, still facing each other.
  Harness h;
  for (int k = 0; k < 8; ++k) h.step({blob(60 + 4.0 * k, 100, 12, 36), blob(200 - 4.0 * k, 100, 12, 36)});
  ASSERT_EQ(h.tracks.size(), 2u);
  const uint64_t left = h.tracks[0].id, right = h.tracks[1].id;
  for (int k = 0; k < 6; ++k) {
    const auto& t = h.step({blob(130, 100, 100, 40)});
    ASSERT_EQ(t.size(), 2u) << "frame " << k << ": the group made no track and lost none";
    for (const auto& tr : t) {
      EXPECT_EQ(tr.state, TrackState::kConfirmed);
      EXPECT_TRUE(tr.in_group);
      EXPECT_EQ(tr.misses, 0u);
    }
  }
  const auto& t = h.step({blob(120, 100, 12, 36), blob(140, 100, 12, 36)});
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].id, left);
  EXPECT_EQ(t[1].id, right);
  EXPECT_EQ(t[0].misses, 0u);
  EXPECT_EQ(t[1].misses, 0u);
  EXPECT_LT(t[0].centroid_px.x(), t[1].centroid_px.x());  // each took its own, not swapped
  EXPECT_FALSE(t[0].in_group);
  EXPECT_EQ(h.counters.tracks_created, 2u);
}

TEST(Tracker, AppearanceTellsWhoIsWhoWhenPositionCannot) {
  // A bright and a dark person stand at x = 100 and x = 130 (confirmed). Next frame, the
  // blobs are at 112 (dark) and 118 (bright): by position alone the bright track would take
  // the dark blob (12 + 12 px against 18 + 18); the grey-level histograms say otherwise.
  cv::Mat grey(240, 320, CV_8UC1, cv::Scalar(120)), mask(240, 320, CV_8UC1, cv::Scalar(0));
  const auto draw = [&](int bright_x, int dark_x) {
    grey = cv::Scalar(120);
    mask = cv::Scalar(0);
    grey(cv::Rect(bright_x - 6, 85, 12, 30)) = cv::Scalar(220);
    grey(cv::Rect(dark_x - 6, 85, 12, 30)) = cv::Scalar(30);
    mask(cv::Rect(bright_x - 6, 85, 12, 30)) = cv::Scalar(255);
    mask(cv::Rect(dark_x - 6, 85, 12, 30)) = cv::Scalar(255);
  };
  for (const double weight : {0.0, 1.0}) {
    TrackerParams p = test_params();
    p.appearance_weight = weight;
    p.merge_inside_fraction = 0.0;
    Harness h(p);
    for (int k = 0; k < 4; ++k) {
      draw(100, 130);
      h.tracker.update(std::vector<vision::Blob>{blob(100, 100, 12, 30), blob(130, 100, 12, 30)}, h.stamp, h.tracks,
                       h.counters, {&mask, 1.0, &grey});
      h.stamp += kPeriodNs;
    }
    ASSERT_EQ(h.tracks.size(), 2u);
    draw(118, 112);
    h.tracker.update(std::vector<vision::Blob>{blob(112, 100, 12, 30), blob(118, 100, 12, 30)}, h.stamp, h.tracks,
                     h.counters, {&mask, 1.0, &grey});
    ASSERT_EQ(h.tracks.size(), 2u);
    EXPECT_EQ(h.tracks[0].blob_index, weight > 0 ? 1 : 0) << "the bright track (id 1) with weight " << weight;
  }
}

TEST(Tracker, NonIncreasingStampIsCountedAndPredictsNothing) {
  Harness h;
  for (int k = 0; k < 10; ++k) h.step({blob(100 + 2.0 * k, 100)});
  h.stamp -= kPeriodNs;  // the same stamp again
  h.step({});
  EXPECT_EQ(h.counters.non_increasing_stamps, 1u);
  EXPECT_NEAR(h.tracks[0].centroid_px.x(), 118.0, 0.5);
}

TEST(Tracker, AfterAStampThatWentBackTimeCountsFromIt) {
  Harness h;
  for (int k = 0; k < 10; ++k) h.step({blob(100 + 2.0 * k, 100)});
  h.stamp -= 30LL * 1'000'000'000LL;  // the wall clock stepped back 30 s
  h.step({blob(120, 100)});
  EXPECT_EQ(h.counters.non_increasing_stamps, 1u);
  // The next frame is one period later again: predicted and matched as before the step.
  const auto& t = h.step({blob(122, 100)});
  EXPECT_EQ(h.counters.non_increasing_stamps, 1u);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].misses, 0u);
  EXPECT_NEAR(t[0].centroid_px.x(), 122.0, 0.5);
}

TEST(Tracker, AGapInTheStampsIsCountedAndPredictsNothingAcrossIt) {
  Harness h;
  for (int k = 0; k < 10; ++k) h.step({blob(100 + 2.0 * k, 100)});
  // The wall clock steps an hour ahead: the coasting track is not carried 60 px/s x 3600 s.
  h.stamp += 3600LL * 1'000'000'000LL;
  h.step({});
  EXPECT_EQ(h.counters.stamp_gaps, 1u);
  EXPECT_EQ(h.counters.non_increasing_stamps, 0u);
  ASSERT_EQ(h.tracks.size(), 1u);
  EXPECT_NEAR(h.tracks[0].centroid_px.x(), 118.0, 0.5);
  // And it is matched again on the next frame after the gap.
  const auto& t = h.step({blob(122, 100)});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].misses, 0u);
}

TEST(Tracker, RejectsBadParams) {
  TrackerParams p = test_params();
  p.delete_after_misses = 1;  // below lost_after_misses
  EXPECT_THROW(MultiTargetTracker(p, nullptr), Error);
  p = test_params();
  p.image_filter.alpha = 3.0;
  EXPECT_THROW(MultiTargetTracker(p, nullptr), Error);
}

}  // namespace
}  // namespace argus::surveillance
