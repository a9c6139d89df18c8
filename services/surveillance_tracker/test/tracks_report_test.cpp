// `argus report tracks`' pure part: the summary counts what the log holds (spans, long-lived
// ids, gaps, events), the contact sheet picks frames with confirmed tracks, the drawings have
// the sizes asked for and refuse bad input.
#include "services/surveillance_tracker/report/tracks_report.hpp"

#include <gtest/gtest.h>

#include "common/core/error.hpp"

namespace argus::surveillance::report {
namespace {

Track track(uint64_t id, TrackState state, double x) {
  Track t;
  t.id = id;
  t.state = state;
  t.box_px = cv::Rect2d(x, 20, 10, 30);
  t.centroid_px = {x + 5, 35};
  t.bottom_px = {x + 5, 50};
  t.has_ground = true;
  t.ground_m = {x / 10.0, 2.0};
  return t;
}

// 40 frames at 10 Hz: id 1 confirmed in frames 5..39, id 2 tentative throughout, id 3
// confirmed in 10..19; frame index 25 missing (a gap); one intrusion and one exit of id 1.
TracksLog example() {
  TracksLog log;
  for (uint64_t k = 0; k < 41; ++k) {
    if (k == 25) continue;
    FrameTracks f;
    f.stamp_ns = static_cast<int64_t>(k) * 100'000'000;
    f.frame_index = k;
    f.tracks.push_back(track(1, k >= 5 ? TrackState::kConfirmed : TrackState::kTentative, 10.0 + static_cast<double>(k)));
    f.tracks.push_back(track(2, TrackState::kTentative, 100));
    if (k >= 10 && k < 20) f.tracks.push_back(track(3, TrackState::kConfirmed, 60));
    log.frames.push_back(f);
  }
  ZoneEventRecord in, out;
  in.event.kind = ZoneEvent::Kind::kIntrusion;
  in.event.track_id = 1;
  in.event.area_id = 7;
  in.event.stamp_ns = 1'200'000'000;
  in.area_name = "gate";
  out = in;
  out.event.kind = ZoneEvent::Kind::kExit;
  out.event.stamp_ns = 2'000'000'000;
  log.events = {in, out};
  return log;
}

TEST(TracksReport, SummaryCountsSpansGapsAndEvents) {
  const TracksLog log = example();
  const TracksSummary s = summarize(log, 30);
  EXPECT_EQ(s.frames, 40u);
  EXPECT_DOUBLE_EQ(s.duration_s, 4.0);
  EXPECT_EQ(s.track_ids, 3u);
  EXPECT_EQ(s.confirmed_ids, 2u);
  EXPECT_EQ(s.long_lived_ids, 1u);  // id 1: 35 confirmed frames; id 3: 10
  EXPECT_EQ(s.max_confirmed_at_once, 2u);
  EXPECT_EQ(s.longest.id, 1u);
  EXPECT_EQ(s.longest.first_frame, 5u);
  EXPECT_EQ(s.longest.last_frame, 40u);
  EXPECT_EQ(s.frames_with_gaps, 1u);
  EXPECT_EQ(s.intrusions, 1u);
  EXPECT_EQ(s.exits, 1u);
  const std::string text = format_summary(s, log);
  EXPECT_EQ(text.rfind("frames: 40\n", 0), 0u) << text;
  EXPECT_NE(text.find("longest_track: id 1, frames 5-40 (36 frames)"), std::string::npos) << text;
  EXPECT_NE(text.find("t=1.20 s  intrusion  track 1  area 7 'gate'"), std::string::npos) << text;
  EXPECT_EQ(text, format_summary(summarize(example(), 30), example()));  // same log, same text
}

TEST(TracksReport, ContactSheetPicksFramesWithConfirmedTracksEvenly) {
  const TracksLog log = example();
  const auto picks = contact_sheet_frames(log, 4);
  ASSERT_EQ(picks.size(), 4u);
  EXPECT_EQ(log.frames[picks.front()].frame_index, 5u);  // the first frame with a confirmed track
  EXPECT_EQ(picks.back(), log.frames.size() - 1);
  EXPECT_TRUE(std::is_sorted(picks.begin(), picks.end()));
  EXPECT_EQ(contact_sheet_frames(log, 100).size(), 35u);  // fewer frames than asked: all of them
  EXPECT_TRUE(contact_sheet_frames(TracksLog{}, 4).empty());
}

TEST(TracksReport, DrawingsHaveTheAskedSizesAndRefuseBadInput) {
  const TracksLog log = example();
  const cv::Mat grey(120, 160, CV_8UC1, cv::Scalar(90));
  const cv::Mat drawn = draw_frame(grey, log, 20, std::nullopt);
  EXPECT_EQ(drawn.type(), CV_8UC3);
  EXPECT_EQ(drawn.size(), grey.size());
  EXPECT_GT(cv::norm(drawn.reshape(1), cv::Mat(grey.rows, grey.cols * 3, CV_8UC1, cv::Scalar(90)), cv::NORM_L1), 0.0);
  EXPECT_THROW((void)draw_frame(cv::Mat(), log, 0, std::nullopt), Error);
  EXPECT_THROW((void)draw_frame(grey, log, log.frames.size(), std::nullopt), Error);
  const cv::Mat sheet = contact_sheet({drawn, drawn, drawn}, 2, 80);
  EXPECT_EQ(sheet.cols, 2 * 80 + 3 * 4);
  EXPECT_EQ(sheet.rows, 2 * 60 + 3 * 4);
  const cv::Mat ground = draw_ground_tracks(log, {}, 640, 480);
  EXPECT_EQ(ground.size(), cv::Size(640, 480));
  TracksLog no_ground = log;
  for (auto& f : no_ground.frames) for (auto& t : f.tracks) t.has_ground = false;
  EXPECT_TRUE(draw_ground_tracks(no_ground, {}).empty());
  EXPECT_NE(id_colour(1), id_colour(2));
}

}  // namespace
}  // namespace argus::surveillance::report
