// The gaze loop of the surveillance scenario in one process (plaza world, head plant,
// GazeTracker), scored against the world's ground truth with the targets of issue 9.
#include "services/binocular_tracker/offline/gaze_closed_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/core/time.hpp"


namespace argus::gaze {
namespace {

/// The walker of the main scenario: enters 8.3 m ahead of the head, 25° to its left, and walks
/// towards it and across its view to 4.2 m (3-8 m: the depth range).
GazeLoopParams walker_scenario() {
  GazeLoopParams p;
  p.world = plaza_world(rounded_path({{-3.5, -4.5}, {2.0, -7.0}, {3.0, -9.0}}));
  p.initial_pan_rad = 0.2;  // the saccade after the cue is ~15°
  p.duration_s = 6.0;
  return p;
}

bool pursuing(GazeState s) { return s == GazeState::kPursuit || s == GazeState::kVergence; }

struct Scores {
  double max_error_px = 0.0;      ///< worst true fixation error (either eye) in pursuit
  int pursuit_frames = 0;
  double max_depth_error = 0.0;   ///< worst |D − D_true| / D_true at 3-8 m
  int depth_frames = 0;
};

Scores score(const GazeLoopResult& r) {
  Scores s;
  for (const GazeLoopFrame& f : r.frames) {
    if (!pursuing(f.status.state) || !f.tracked_point_known || !f.tracked_point_in_view) continue;
    ++s.pursuit_frames;
    s.max_error_px = std::max({s.max_error_px, f.true_left_error_px.norm(), f.true_right_error_px.norm()});
    if (f.status.position_valid && f.true_depth_m >= 3.0 && f.true_depth_m <= 8.0) {
      ++s.depth_frames;
      s.max_depth_error =
          std::max(s.max_depth_error, std::fabs(f.status.depth_m - f.true_depth_m) / f.true_depth_m);
    }
  }
  return s;
}

bool any_loss_after(const GazeLoopResult& r, double t0_s) {
  for (const GazeTransition& t : r.transitions) {
    if (t.to == GazeState::kWaiting && time::ns_to_s(t.stamp_ns) > t0_s) return true;
  }
  return false;
}

// Issue 9: "after the intrusion the target is fixated within 0.5 s of simulated time".
TEST(GazeClosedLoop, FixatesTheCuedWalkerWithinHalfASecond) {
  const GazeLoopResult r = run_gaze_closed_loop(walker_scenario());
  SCOPED_TRACE(format_result(r));
  ASSERT_GE(r.first_cue_s, 0.0);
  ASSERT_GE(r.fixated_s, 0.0);
  EXPECT_LE(r.fixated_s - r.first_cue_s, 0.5);  // measured: 0.28 s
  // The fixated point is on the walker (the left optical axis met it when the saccade settled)
  // and both eyes look at it within 2 px (truth) at the Fixation → Pursuit transition.
  bool checked = false;
  for (const GazeLoopFrame& f : r.frames) {
    if (f.t_s != r.fixated_s) continue;
    ASSERT_TRUE(f.tracked_point_known);
    EXPECT_LT(f.true_left_error_px.norm(), 2.0);
    EXPECT_LT(f.true_right_error_px.norm(), 2.0);
    checked = true;
  }
  EXPECT_TRUE(checked);
}

// Issue 30: the lens focuses on the saccade's aim while the head moves, so that the first
// fixation frame already has the walker in focus (before, the focus waited for the first
// triangulated depth and stayed at infinity through the fixation). With the eyes through the
// thin lens, so that the offline loop's defocused frames are exercised too.
TEST(GazeClosedLoop, TheLensIsFocusedOnTheWalkerWhenTheSaccadeEnds) {
  GazeLoopParams p = walker_scenario();
  p.duration_s = 1.5;
  p.eyes.defocus = world::DefocusParams{};
  const GazeLoopResult r = run_gaze_closed_loop(p);
  SCOPED_TRACE(format_result(r));
  ASSERT_GE(r.fixated_s, 0.0);
  bool checked = false;
  for (const GazeLoopFrame& f : r.frames) {
    if (f.status.state != GazeState::kFixation || !(f.true_depth_m > 0.0)) continue;
    // The walker is 6-8 m away: 0.13-0.17 dpt, 0.02 dpt the cue's and the polynomial's slack.
    EXPECT_NEAR(f.status.focus_dioptre, 1.0 / f.true_depth_m, 0.02) << "t " << f.t_s;
    checked = true;
    break;
  }
  EXPECT_TRUE(checked);
}

// Issue 9: "the fixation error stays under 5 px during pursuit at walking speed" (1.3 m/s,
// 8.3 m → 4.2 m, turning on a 1 m arc), and "the depth error is under 3% at 3-8 m".
TEST(GazeClosedLoop, PursuitErrorUnderFivePxAndDepthErrorUnderThreePercent) {
  const GazeLoopResult r = run_gaze_closed_loop(walker_scenario());
  SCOPED_TRACE(format_result(r));
  const Scores s = score(r);
  EXPECT_GT(s.pursuit_frames, 120);  // of 150 frames: pursuit from 0.6 s to the end
  EXPECT_LT(s.max_error_px, 5.0);    // measured: 3.5 px
  EXPECT_GT(s.depth_frames, 120);
  EXPECT_LT(s.max_depth_error, 0.03);  // measured: 0.85 %
  EXPECT_FALSE(any_loss_after(r, 0.0));
  EXPECT_EQ(r.counters.bad_frames, 0u);
  // The template was cut where the walker moved after the gross saccade (acquire_moving_target
  // on the tracker's own float grey images), not blindly at the fovea's centre.
  EXPECT_EQ(r.counters.acquired_by_motion, 1u);
  EXPECT_EQ(r.counters.acquired_at_centre, 0u);
}

// The tracker's track of the walker drifts 3 m behind them (a track of their upper body; the
// cross-check of seed 001 §2.1 flags it): without another track the head re-acquires where
// that track says; when the tracker also has the walker as another track, the head follows
// that one and goes on pursuing.
TEST(GazeClosedLoop, AFollowedTrackThatDisagreesHandsOverToTheTrackOnTheTarget) {
  GazeLoopParams p = walker_scenario();
  p.cue_offset_from_s = 2.0;
  p.cue_offset_m = {0.0, 3.0};
  const auto reacquired = [](const GazeLoopResult& r) {
    return std::any_of(r.transitions.begin(), r.transitions.end(),
                       [](const GazeTransition& t) { return t.cause == TransitionCause::kCrossCheckFailed; });
  };
  const GazeLoopResult alone = run_gaze_closed_loop(p);
  EXPECT_TRUE(reacquired(alone)) << format_result(alone);
  EXPECT_EQ(alone.counters.track_handovers, 0u);

  p.truth_as_other_track = true;
  const GazeLoopResult handed = run_gaze_closed_loop(p);
  SCOPED_TRACE(format_result(handed));
  EXPECT_FALSE(reacquired(handed));
  EXPECT_EQ(handed.counters.track_handovers, 1u);
  EXPECT_FALSE(any_loss_after(handed, 0.0));
  EXPECT_TRUE(pursuing(handed.frames.back().status.state));
  EXPECT_EQ(handed.frames.back().status.track_id, p.target_id + 1);
}

// Issue 9: "a target that leaves the field of view brings the head back to Waiting". The
// walker walks past the head's right side beyond the pan limit (−96.3°); the cues stop when
// it leaves the critical area (y < −10 m), as the surveillance tracker's would.
TEST(GazeClosedLoop, AWalkerLeavingTheViewBringsTheHeadBackToWaiting) {
  GazeLoopParams p;
  p.world = plaza_world(rounded_path({{2.0, -7.0}, {5.0, -7.0}, {5.0, -14.5}}));
  p.initial_pan_rad = -0.2;
  p.duration_s = 7.6;  // the walker reaches the end of its path at ~7.9 s and turns back
  const GazeLoopResult r = run_gaze_closed_loop(p);
  SCOPED_TRACE(format_result(r));
  ASSERT_GE(r.fixated_s, 0.0);
  // The walker's chest leaves the left image for good at some time; the head is in Waiting
  // within lost_timeout + a frame (or a fixation timeout after a µsaccade to the limit) of it.
  double left_view_s = -1.0;
  for (const GazeLoopFrame& f : r.frames) {
    if (f.target_in_left_image) left_view_s = -1.0;
    else if (left_view_s < 0 && f.t_s > r.fixated_s) left_view_s = f.t_s;
  }
  ASSERT_GT(left_view_s, 0.0) << "the walker never left the view";
  EXPECT_EQ(r.frames.back().status.state, GazeState::kWaiting);
  bool lost = false;
  for (const GazeTransition& t : r.transitions) {
    const double ts = time::ns_to_s(t.stamp_ns);
    if (t.to == GazeState::kWaiting && ts >= left_view_s - 1.0 && ts <= left_view_s + 1.2) lost = true;
  }
  EXPECT_TRUE(lost);
}

// Issue 9: "a target partly hidden for a moment (a pillar between it and the head) is still
// pursued afterwards". A 0.12 m pillar 3.7 m from the head crosses the walker (6 m) at
// t ≈ 2.3 s; the right eye's match is rejected from 2.32 s (the stereo consistency check: the
// pillar hides the point in the right eye first) and the target is "not seen" for 0.32 s.
// With the default lost_timeout_s (0.5 s) the pursuit goes on through the occlusion on the
// Kalman prediction and the target is fixated again afterwards. Measured: no loss; the worst
// true error, during the occlusion, 6.6 px. (With 0.3 s, the earlier default, the head went
// to Waiting at 2.6 s and re-acquired from the cue at 3.2 s.)
TEST(GazeClosedLoop, APillarHidingTheWalkerForAMomentDoesNotEndThePursuit) {
  GazeLoopParams p = walker_scenario();
  p.extra_boxes.push_back(pillar(-0.3, -8.3));
  const GazeLoopResult r = run_gaze_closed_loop(p);
  SCOPED_TRACE(format_result(r));
  ASSERT_GE(r.fixated_s, 0.0);
  EXPECT_FALSE(any_loss_after(r, r.fixated_s));
  // The pillar did hide the point, and afterwards (from 3.5 s) the error is under 5 px again.
  int hidden = 0, after = 0;
  for (const GazeLoopFrame& f : r.frames) {
    if (f.tracked_point_known && !f.tracked_point_in_view && f.t_s > 1.0) ++hidden;
    if (f.t_s < 3.5) continue;
    ASSERT_TRUE(pursuing(f.status.state)) << f.t_s;
    ASSERT_TRUE(f.tracked_point_known);
    EXPECT_LT(std::max(f.true_left_error_px.norm(), f.true_right_error_px.norm()), 5.0) << f.t_s;
    ++after;
  }
  EXPECT_GT(hidden, 0) << "the pillar never hid the fixated point";
  EXPECT_GT(after, 50);
}

// Issue 9: "the scenario twice gives byte-identical head command topics".
TEST(GazeClosedLoop, SameRunTwiceIsBitIdentical) {
  GazeLoopParams p = walker_scenario();
  p.duration_s = 3.0;
  const GazeLoopResult a = run_gaze_closed_loop(p);
  const GazeLoopResult b = run_gaze_closed_loop(p);
  EXPECT_GT(a.command_count, 200u);
  EXPECT_EQ(a.command_count, b.command_count);
  EXPECT_EQ(a.command_digest, b.command_digest);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    ASSERT_EQ(a.frames[i].status.state, b.frames[i].status.state) << i;
    ASSERT_EQ(a.frames[i].status.left_error_px, b.frames[i].status.left_error_px) << i;  // exact
    ASSERT_EQ(a.frames[i].status.depth_m, b.frames[i].status.depth_m) << i;
  }
  EXPECT_EQ(format_result(a, true), format_result(b, true));
}

}  // namespace
}  // namespace argus::gaze
