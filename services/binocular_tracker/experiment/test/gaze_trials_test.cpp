// The worlds of `argus experiment gaze`: a seed gives one world, always the same; every world
// puts its intruder into the critical area at the depths and times asked, keeps the other
// people out of it, and stays inside the walls; the verdicts follow the issue's targets.

#include <gtest/gtest.h>

#include <set>

#include "common/core/error.hpp"
#include "common/world/world.hpp"
#include "services/binocular_tracker/experiment/gaze_trials.hpp"

namespace argus::gaze::experiment {
namespace {

config::WorldConfig plaza_base() {
  config::WorldConfig w;
  w.set_scene(config::WorldConfig::PLAZA);
  w.mutable_plaza()->set_random_people(3);
  auto* p = w.mutable_plaza()->add_person();  // replaced by the trial's people
  p->set_id(7);
  p->add_waypoint()->set_x_m(1.0);
  p->add_waypoint()->set_x_m(2.0);
  return w;
}

bool inside(const Eigen::Vector2d& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double grow = 0.0) {
  return p.x() >= lo.x() - grow && p.x() <= hi.x() + grow && p.y() >= lo.y() - grow && p.y() <= hi.y() + grow;
}

TEST(GazeTrials, ASeedGivesOneWorldAndOtherSeedsOthers) {
  const TrialRanges r;
  const TrialSpec a = make_trial(plaza_base(), r, 11), b = make_trial(plaza_base(), r, 11);
  EXPECT_EQ(a.world.SerializeAsString(), b.world.SerializeAsString());
  EXPECT_EQ(describe(a), describe(b));
  std::set<std::string> worlds;
  for (uint64_t seed = 1; seed <= 50; ++seed) worlds.insert(make_trial(plaza_base(), r, seed).world.SerializeAsString());
  EXPECT_EQ(worlds.size(), 50u);
}

TEST(GazeTrials, TheIntruderEntersTheAreaAtTheTimeDrawnAndTheOthersStayOut) {
  const TrialRanges r;
  std::set<Approach> approaches;
  uint32_t max_others = 0, pillars = 0, seconds = 0, lights = 0, first_ten_pillars = 0;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    const TrialSpec t = make_trial(plaza_base(), r, seed);
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + describe(t));
    approaches.insert(t.approach);
    max_others = std::max(max_others, t.others);
    pillars += t.pillars;
    if (seed <= 10) first_ten_pillars += t.pillars;
    seconds += t.second_intruder;
    lights += t.brightness_change_s >= 0;
    EXPECT_GE(t.speed_mps, r.min_speed_mps);
    EXPECT_LE(t.speed_mps, r.max_speed_mps);
    EXPECT_LE(t.entry_s, r.max_entry_s + 1e-9);
    const double depth = (t.inner_m - r.head_m).norm();
    EXPECT_GE(depth, r.min_depth_m);
    EXPECT_LE(depth, r.max_depth_m);
    EXPECT_EQ(t.world.target_id(), kIntruderId);
    EXPECT_EQ(t.world.seed(), seed);
    EXPECT_EQ(t.world.plaza().random_people(), 0u);

    // Walk the world: where is everyone over the run?
    const world::World w(t.world);
    std::vector<world::MoverState> people;
    double entered_s = -1.0;
    for (double time = 0.0; time <= r.duration_s; time += 0.04) {
      ASSERT_EQ(w.people_at(time, people), world::Status::kOk);
      for (const auto& m : people) {
        const Eigen::Vector2d p = m.position_m.head<2>();
        EXPECT_TRUE(inside(p, r.walk_min_m, r.walk_max_m, 0.01)) << "person " << m.id << " at " << p.transpose();
        if (m.id == kIntruderId && entered_s < 0 && inside(p, r.area_min_m, r.area_max_m)) entered_s = time;
        if (m.id != kIntruderId && m.id != kSecondIntruderId) {
          EXPECT_FALSE(inside(p, r.area_min_m, r.area_max_m, 1.0)) << "person " << m.id << " at " << p.transpose();
        }
      }
    }
    // The rounded corner may cut into the area a little before the nominal entry point.
    ASSERT_GE(entered_s, 0.0) << "the intruder never enters the area";
    EXPECT_NEAR(entered_s, t.entry_s, 0.6);
  }
  EXPECT_EQ(approaches.size(), 4u);
  EXPECT_EQ(max_others, r.max_others);
  // About 30 % each (60 of 200): drawn, and not always.
  EXPECT_GT(pillars, 30u);
  EXPECT_LT(pillars, 90u);
  // Neighbouring seeds draw independently (a stream seeded at seed·γ made seed s + 1's draws
  // seed s's shifted by one, and 7 of seeds 1-8 had a pillar): seeds 1-10 are a sample like
  // any other.
  EXPECT_LT(first_ten_pillars, 7u);
  EXPECT_GT(seconds, 30u);
  EXPECT_GT(lights, 30u);
}

TEST(GazeTrials, ABaseThatIsNotAPlazaOrRangesWithoutRoomAreRefused) {
  config::WorldConfig city;
  city.set_scene(config::WorldConfig::CITY);
  EXPECT_THROW((void)make_trial(city, TrialRanges{}, 1), Error);
  TrialRanges far;
  far.min_depth_m = 50.0;
  far.max_depth_m = 60.0;
  EXPECT_THROW((void)make_trial(plaza_base(), far, 1), Error);
}

TrialResult ran_with(double delay_s, double p95, double max, size_t off, size_t checked, size_t losses, double depth_p95) {
  TrialResult r;
  r.ran = true;
  r.summary.fixated_s = 1.0 + delay_s;
  r.summary.fixation_delay_s = delay_s;
  r.summary.p95_on_target_error_px = p95;
  r.summary.max_on_target_error_px = max;
  r.summary.off_target_frames = off;
  r.summary.truth_frames = checked;
  r.summary.losses = losses;
  r.summary.depth_frames = 100;
  r.summary.p95_depth_error = depth_p95;
  return r;
}

TEST(GazeTrials, TheVerdictsAreTheIssuesTargets) {
  const TrialVerdict good = judge(ran_with(0.4, 3.0, 8.0, 2, 100, 1, 0.02));
  EXPECT_TRUE(good.fixated_in_time && good.pursuit_ok && good.losses_ok && good.depth_ok);
  EXPECT_FALSE(judge(ran_with(0.6, 3.0, 8.0, 0, 100, 0, 0.02)).fixated_in_time);
  EXPECT_FALSE(judge(ran_with(0.4, 5.5, 8.0, 0, 100, 0, 0.02)).pursuit_ok);
  EXPECT_FALSE(judge(ran_with(0.4, 3.0, 10.5, 0, 100, 0, 0.02)).pursuit_ok);
  EXPECT_FALSE(judge(ran_with(0.4, 3.0, 8.0, 6, 100, 0, 0.02)).pursuit_ok) << "6 % of the matches on someone else";
  EXPECT_FALSE(judge(ran_with(0.4, 3.0, 8.0, 0, 0, 0, 0.02)).pursuit_ok) << "no checked frame: nothing pursued";
  EXPECT_FALSE(judge(ran_with(0.4, 3.0, 8.0, 0, 100, 2, 0.02)).losses_ok);
  EXPECT_FALSE(judge(ran_with(0.4, 3.0, 8.0, 0, 100, 0, 0.031)).depth_ok);
  TrialResult failed;
  failed.failure = "launch";
  const TrialVerdict none = judge(failed);
  EXPECT_FALSE(none.fixated_in_time || none.pursuit_ok || none.losses_ok || none.depth_ok || none.focus_ok);
  // Accommodation: the target in the depth of field in >= 95 % of the focus frames.
  TrialResult focused = ran_with(0.4, 3.0, 8.0, 0, 100, 0, 0.02);
  focused.summary.focus_frames = 100;
  focused.summary.focus_in_field_frames = 95;
  EXPECT_TRUE(judge(focused).focus_ok);
  EXPECT_DOUBLE_EQ(in_focus_share(focused.summary), 0.95);
  focused.summary.focus_in_field_frames = 94;
  EXPECT_FALSE(judge(focused).focus_ok);
  focused.summary.focus_frames = 0;  // no such frame: nothing to hold against it
  EXPECT_TRUE(judge(focused).focus_ok);
  focused.summary.fixated_s = -1;
  EXPECT_FALSE(judge(focused).focus_ok);
}

TEST(GazeTrials, TheTableCountsTheTargetsAndTheSheetHasATilePerRun) {
  std::vector<TrialResult> results{ran_with(0.4, 3.0, 8.0, 0, 100, 0, 0.02), ran_with(0.9, 3.0, 8.0, 0, 100, 0, 0.02)};
  results[0].spec = make_trial(plaza_base(), TrialRanges{}, 1);
  results[1].spec = make_trial(plaza_base(), TrialRanges{}, 2);
  TrialResult failed;
  failed.spec = make_trial(plaza_base(), TrialRanges{}, 3);
  failed.failure = "the launch exited with 1";
  results.push_back(failed);
  const std::string md = format_table_markdown(results);
  EXPECT_NE(md.find("F fixated within 0.5 s of the first intrusion: 1/3 (33 %)"), std::string::npos) << md;
  EXPECT_NE(md.find("run failed: the launch exited with 1"), std::string::npos) << md;
  EXPECT_NE(md.find("| in focus % |"), std::string::npos) << md;
  EXPECT_NE(md.find("- A fixated, the target within the lens' depth of field"), std::string::npos) << md;
  const std::string csv = format_table_csv(results);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  const cv::Mat sheet = draw_sheet(results, {cv::Mat(300, 400, CV_8UC3, cv::Scalar::all(128)), cv::Mat(), cv::Mat()}, 2, 200);
  EXPECT_EQ(sheet.cols, 400);
  EXPECT_EQ(sheet.rows, 2 * (150 + 40));
}

TEST(GazeTrials, StateSharesAddUpToOne) {
  report::GazeLog log;
  for (const char* s : {"waiting", "waiting", "saccade", "pursuit"}) {
    report::GazeFrame f;
    f.state = s;
    log.frames.push_back(f);
  }
  const auto share = state_shares(log);
  EXPECT_DOUBLE_EQ(share.at("waiting"), 0.5);
  EXPECT_DOUBLE_EQ(share.at("pursuit"), 0.25);
  EXPECT_TRUE(state_shares(report::GazeLog{}).empty());
  EXPECT_EQ(first_saccade_duration_s(log), -1.0);
  log.frames[2].transitioned = true;  // waiting → saccade at 0.08 s ...
  log.frames[2].previous_state = "waiting";
  log.frames[2].stamp_ns = 80'000'000;
  log.frames[3].transitioned = true;  // ... saccade → fixation at 0.40 s
  log.frames[3].previous_state = "saccade";
  log.frames[3].state = "fixation";
  log.frames[3].stamp_ns = 400'000'000;
  EXPECT_NEAR(first_saccade_duration_s(log), 0.32, 1e-12);
}

}  // namespace
}  // namespace argus::gaze::experiment
