// The gaze state machine of seed 001 §2.4 (Fig. 9): transitions, their causes, the
// micro-saccade rule α − α_min > 0, and the lost target.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/core/error.hpp"
#include "services/binocular_tracker/core/gaze_state.hpp"

namespace argus::gaze {
namespace {

constexpr int64_t kFrameNs = 40'000'000;  // 25 Hz, the seed's frame rate

/// Drives the machine one frame at a time with inputs derived from a template.
struct Harness {
  explicit Harness(const GazeStateParams& p = {}) : machine(p) {}
  GazeStep frame(GazeInputs in) {
    in.stamp_ns = stamp;
    stamp += kFrameNs;
    return machine.step(in);
  }
  GazeStateMachine machine;
  int64_t stamp = 0;
};

GazeInputs visible(double err_px = 0.5, double alpha = 0.001) {
  GazeInputs in;
  in.target_visible = true;
  in.alpha_rad = alpha;
  in.left_error_px = {err_px, 0.0};
  in.right_error_px = {err_px, 0.0};
  return in;
}

/// Waiting → Saccade → Fixation → Pursuit.
void reach_pursuit(Harness& h) {
  GazeInputs cue;
  cue.target_cued = true;
  ASSERT_EQ(h.frame(cue).state, GazeState::kSaccade);
  GazeInputs done;
  done.saccade_complete = true;
  ASSERT_EQ(h.frame(done).state, GazeState::kFixation);
  ASSERT_EQ(h.frame(visible()).state, GazeState::kPursuit);
}

TEST(GazeStateMachine, StartsWaitingAndStaysWithoutACue) {
  Harness h;
  for (int k = 0; k < 5; ++k) {
    const GazeStep s = h.frame({});
    EXPECT_EQ(s.state, GazeState::kWaiting);
    EXPECT_FALSE(s.transition.has_value());
  }
}

TEST(GazeStateMachine, FullPathWithCauses) {
  Harness h;
  GazeInputs cue;
  cue.target_cued = true;
  GazeStep s = h.frame(cue);
  ASSERT_TRUE(s.transition.has_value());
  EXPECT_EQ(s.transition->from, GazeState::kWaiting);
  EXPECT_EQ(s.transition->to, GazeState::kSaccade);
  EXPECT_EQ(s.transition->cause, TransitionCause::kTargetCued);
  EXPECT_EQ(s.transition->stamp_ns, 0);
  EXPECT_FALSE(to_string(s.transition->cause).empty());

  // No vision during the saccade: a visible target does not matter until it is complete.
  s = h.frame(visible());
  EXPECT_EQ(s.state, GazeState::kSaccade);
  EXPECT_FALSE(s.transition.has_value());

  GazeInputs done;
  done.saccade_complete = true;
  s = h.frame(done);
  ASSERT_TRUE(s.transition.has_value());
  EXPECT_EQ(s.transition->to, GazeState::kFixation);
  EXPECT_EQ(s.transition->cause, TransitionCause::kSaccadeComplete);

  // Fixation error above the tolerance (2 px): stays in Fixation.
  s = h.frame(visible(5.0, 0.005));
  EXPECT_EQ(s.state, GazeState::kFixation);
  s = h.frame(visible(1.0));
  ASSERT_TRUE(s.transition.has_value());
  EXPECT_EQ(s.transition->to, GazeState::kPursuit);
  EXPECT_EQ(s.transition->cause, TransitionCause::kFixated);
  EXPECT_FALSE(s.transition->detail.empty());

  // The target leaves the horopter: flow disparity above the enter threshold.
  GazeInputs off = visible(1.0);
  off.flow_disparity_x_px_s = 12.0;
  s = h.frame(off);
  ASSERT_TRUE(s.transition.has_value());
  EXPECT_EQ(s.transition->to, GazeState::kVergence);
  EXPECT_EQ(s.transition->cause, TransitionCause::kLeftHoropter);

  // Hysteresis: between exit (5) and enter (10) it stays in Vergence.
  off.flow_disparity_x_px_s = 7.0;
  EXPECT_EQ(h.frame(off).state, GazeState::kVergence);
  off.flow_disparity_x_px_s = 2.0;
  s = h.frame(off);
  ASSERT_TRUE(s.transition.has_value());
  EXPECT_EQ(s.transition->to, GazeState::kPursuit);
  EXPECT_EQ(s.transition->cause, TransitionCause::kOnHoropter);
  EXPECT_EQ(h.machine.transition_count(), 5u);
}

TEST(GazeStateMachine, PositionDisparityAlsoStartsVergence) {
  Harness h;
  reach_pursuit(h);
  GazeInputs in = visible();
  in.left_error_px = {2.0, 0.0};
  in.right_error_px = {-2.0, 0.0};  // 4 px > 3 px
  const GazeStep s = h.frame(in);
  ASSERT_TRUE(s.transition.has_value());
  EXPECT_EQ(s.transition->cause, TransitionCause::kLeftHoropter);
}

TEST(GazeStateMachine, MicroSaccadeRuleIsAlphaMinusAlphaMinPositive) {
  GazeStateParams p;
  p.alpha_min_rad = 0.03;
  Harness h(p);
  reach_pursuit(h);
  // α == α_min: α − α_min = 0 is not > 0: pursuit goes on.
  EXPECT_EQ(h.frame(visible(1.0, 0.03)).state, GazeState::kPursuit);
  const GazeStep s = h.frame(visible(1.0, 0.0301));
  ASSERT_TRUE(s.transition.has_value());
  EXPECT_EQ(s.transition->from, GazeState::kPursuit);
  EXPECT_EQ(s.transition->to, GazeState::kMicroSaccade);
  EXPECT_EQ(s.transition->cause, TransitionCause::kMicroSaccade);
  // Then like a saccade: complete → Fixation.
  GazeInputs done;
  done.saccade_complete = true;
  const GazeStep f = h.frame(done);
  ASSERT_TRUE(f.transition.has_value());
  EXPECT_EQ(f.transition->from, GazeState::kMicroSaccade);
  EXPECT_EQ(f.transition->to, GazeState::kFixation);
}

TEST(GazeStateMachine, MicroSaccadeHasPriorityOverVergence) {
  Harness h;
  reach_pursuit(h);
  GazeInputs in = visible(1.0, 0.1);
  in.flow_disparity_x_px_s = 50.0;
  const GazeStep s = h.frame(in);
  ASSERT_TRUE(s.transition.has_value());
  EXPECT_EQ(s.transition->to, GazeState::kMicroSaccade);
}

TEST(GazeStateMachine, LostTargetReturnsToWaitingAfterTheTimeoutOnly) {
  GazeStateParams p;
  p.lost_timeout_s = 0.3;
  Harness h(p);
  reach_pursuit(h);
  // A short occlusion (0.2 s, 5 frames): still pursuing, and seen again afterwards.
  for (int k = 0; k < 5; ++k) EXPECT_EQ(h.frame({}).state, GazeState::kPursuit) << k;
  EXPECT_EQ(h.frame(visible()).state, GazeState::kPursuit);
  // Gone for good: lost once more than 0.3 s has passed since it was last seen.
  GazeStep s;
  int frames = 0;
  do {
    s = h.frame({});
    ++frames;
  } while (!s.transition && frames < 100);
  ASSERT_TRUE(s.transition.has_value());
  EXPECT_EQ(s.transition->to, GazeState::kWaiting);
  EXPECT_EQ(s.transition->cause, TransitionCause::kTargetLost);
  EXPECT_EQ(frames, 8);  // 8 × 40 ms = 0.32 s > 0.3 s; 7 × 40 ms = 0.28 s is not
}

TEST(GazeStateMachine, NaNAlphaCountsAsNotSeen) {
  GazeStateParams p;
  p.lost_timeout_s = 0.1;
  Harness h(p);
  reach_pursuit(h);
  GazeStep s;
  for (int k = 0; k < 4; ++k) s = h.frame(visible(1.0, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(s.state, GazeState::kWaiting);
}

TEST(GazeStateMachine, SaccadeThatNeverSettlesTimesOut) {
  GazeStateParams p;
  p.saccade_timeout_s = 0.5;
  Harness h(p);
  GazeInputs cue;
  cue.target_cued = true;
  h.frame(cue);
  GazeStep s;
  for (int k = 0; k < 20 && !s.transition; ++k) s = h.frame({});
  ASSERT_TRUE(s.transition.has_value());
  EXPECT_EQ(s.transition->cause, TransitionCause::kSaccadeTimeout);
  EXPECT_EQ(s.state, GazeState::kWaiting);
}

TEST(GazeStateMachine, FixationThatNeverConvergesTimesOut) {
  GazeStateParams p;
  p.fixation_timeout_s = 0.2;
  Harness h(p);
  GazeInputs cue;
  cue.target_cued = true;
  h.frame(cue);
  GazeInputs done;
  done.saccade_complete = true;
  h.frame(done);
  GazeStep s;
  for (int k = 0; k < 20 && !s.transition; ++k) s = h.frame(visible(8.0, 0.01));
  ASSERT_TRUE(s.transition.has_value());
  EXPECT_EQ(s.transition->cause, TransitionCause::kFixationTimeout);
}

TEST(GazeStateMachine, CrossCheckFailureReacquiresOnlyWhenConfigured) {
  {
    Harness h;
    reach_pursuit(h);
    GazeInputs in = visible();
    in.cross_check_failed = true;
    const GazeStep s = h.frame(in);
    ASSERT_TRUE(s.transition.has_value());
    EXPECT_EQ(s.transition->to, GazeState::kSaccade);
    EXPECT_EQ(s.transition->cause, TransitionCause::kCrossCheckFailed);
  }
  {
    GazeStateParams p;
    p.reacquire_on_cross_check = false;
    Harness h(p);
    reach_pursuit(h);
    GazeInputs in = visible();
    in.cross_check_failed = true;
    EXPECT_EQ(h.frame(in).state, GazeState::kPursuit);
  }
}

TEST(GazeStateMachine, NonIncreasingStampsAreCountedAndDoNotAdvanceTime) {
  GazeStateParams p;
  p.lost_timeout_s = 0.1;
  GazeStateMachine m(p);
  GazeInputs cue;
  cue.target_cued = true;
  cue.stamp_ns = 1'000'000'000;
  m.step(cue);
  GazeInputs done;
  done.saccade_complete = true;
  done.stamp_ns = 1'040'000'000;
  m.step(done);
  GazeInputs in = visible();
  in.stamp_ns = 1'080'000'000;
  m.step(in);
  ASSERT_EQ(m.state(), GazeState::kPursuit);
  GazeInputs old;
  old.stamp_ns = 500'000'000;  // from the past: no time passes, the target is not lost
  for (int k = 0; k < 10; ++k) m.step(old);
  EXPECT_EQ(m.state(), GazeState::kPursuit);
  EXPECT_EQ(m.non_increasing_stamps(), 10u);
}

TEST(ViewAngle, FromPointsAndFromImages) {
  const Scalar a = view_angle_rad({0, 0, 1}, {5, 0, 1}, {5, 0.5, 1});
  ASSERT_TRUE(a.ok());
  EXPECT_NEAR(a.value, std::atan2(0.5, 5.0), 1e-12);
  EXPECT_EQ(view_angle_rad({0, 0, 1}, {0, 0, 1}, {5, 0, 1}).status, Status::kDegenerate);
  const Scalar b = view_angle_from_image_rad({3, 4}, {1, 0}, 500.0);
  ASSERT_TRUE(b.ok());
  EXPECT_NEAR(b.value, std::atan(5.0 / 500.0), 1e-12);
  EXPECT_EQ(view_angle_from_image_rad({3, 4}, {1, 0}, 0.0).status, Status::kDegenerate);
  EXPECT_EQ(view_angle_from_image_rad({std::nan(""), 4}, {1, 0}, 500.0).status, Status::kNonFinite);
}

TEST(GazeStateMachine, RejectsBadParams) {
  GazeStateParams p;
  p.alpha_min_rad = 0.0;
  EXPECT_THROW(GazeStateMachine{p}, Error);
  p = {};
  p.vergence_exit_flow_px_s = p.vergence_enter_flow_px_s;
  EXPECT_THROW(GazeStateMachine{p}, Error);
  p = {};
  p.lost_timeout_s = std::nan("");
  EXPECT_THROW(GazeStateMachine{p}, Error);
}

}  // namespace
}  // namespace argus::gaze
