#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "services/replay/core/playback_control.hpp"

namespace argus::replay {
namespace {

TEST(ControlCommand, ParsesTheDocumentedCommands) {
  std::string err;
  EXPECT_EQ(parse_control_command("p", &err)->kind, ControlCommand::Kind::kPause);
  EXPECT_EQ(parse_control_command("resume", &err)->kind, ControlCommand::Kind::kResume);
  EXPECT_EQ(parse_control_command(" ", &err)->kind, ControlCommand::Kind::kToggle);
  const auto s = parse_control_command("step 5", &err);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->kind, ControlCommand::Kind::kStep);
  EXPECT_EQ(s->count, 5u);
  EXPECT_EQ(parse_control_command("s", &err)->count, 1u);
  EXPECT_FALSE(parse_control_command("step -1", &err));
  EXPECT_NE(err.find("positive"), std::string::npos);
  EXPECT_FALSE(parse_control_command("jump", &err));
  EXPECT_NE(err.find("unknown command 'jump'"), std::string::npos);
  EXPECT_FALSE(parse_control_command("pause now", &err));
  EXPECT_FALSE(parse_control_command("", &err));
}

TEST(PlaybackControl, StepsReleaseExactlyNMessagesThenHold) {
  PlaybackControl c(true);
  bool stop = false;
  const auto stop_fn = [&] { return stop; };
  c.apply({ControlCommand::Kind::kStep, 2});
  EXPECT_TRUE(c.wait_turn(stop_fn).go);
  EXPECT_TRUE(c.wait_turn(stop_fn).go);
  // The third waits until resumed from another thread: the resume comes once the wait has
  // begun (the wait asks `stop` as it waits), however late this thread gets there.
  std::atomic<bool> waiting{false};
  std::thread resumer([&] {
    while (!waiting.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    c.apply({ControlCommand::Kind::kResume, 1});
  });
  const auto t = c.wait_turn([&] {
    waiting = true;
    return stop;
  });
  resumer.join();
  EXPECT_TRUE(t.go);
  EXPECT_TRUE(t.was_waiting);
  EXPECT_FALSE(c.paused());
  EXPECT_FALSE(c.wait_turn(stop_fn).was_waiting);  // running: no rebase
}

TEST(PlaybackControl, StopEndsTheWait) {
  PlaybackControl c(true);
  bool stop = true;
  EXPECT_FALSE(c.wait_turn([&] { return stop; }).go);
}

}  // namespace
}  // namespace argus::replay
