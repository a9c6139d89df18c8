// MatchWatch (common/dds/match_watch.hpp): which discovered peers a local endpoint never matched.

#include "common/dds/match_watch.hpp"

#include <gtest/gtest.h>

namespace argus::dds {
namespace {

using namespace std::chrono_literals;
using Clock = MatchWatch::Clock;

EndpointInfo endpoint(const std::string& guid, bool writer, const std::string& topic = "system/step_done",
                      bool reliable = true, int durability = 0) {
  return {guid, guid.substr(0, 2), topic, "argus::msg::StepDone", writer, reliable, durability};
}

TEST(CouldMatch, SameTopicAndTypeAndTheReaderAsksNoMoreThanTheWriterOffers) {
  EXPECT_TRUE(could_match(endpoint("w", true), endpoint("r", false)));
  EXPECT_TRUE(could_match(endpoint("r", false), endpoint("w", true)));
  EXPECT_FALSE(could_match(endpoint("w", true), endpoint("w2", true)));                  // two writers
  EXPECT_FALSE(could_match(endpoint("w", true), endpoint("r", false, "other/topic")));   // another topic
  EXPECT_FALSE(could_match(endpoint("w", true, "t", false), endpoint("r", false, "t", true)));  // BE writer
  EXPECT_TRUE(could_match(endpoint("w", true, "t", true), endpoint("r", false, "t", false)));   // BE reader
  EXPECT_FALSE(could_match(endpoint("w", true, "t", true, 0), endpoint("r", false, "t", true, 1)));  // volatile w
  EXPECT_TRUE(could_match(endpoint("w", true, "t", true, 1), endpoint("r", false, "t", true, 0)));
  EndpointInfo other_type = endpoint("r", false);
  other_type.type = "argus::msg::Image";
  EXPECT_FALSE(could_match(endpoint("w", true), other_type));
}

TEST(MatchWatch, APeerUnmatchedForTheBoundIsOverdueOnceAndAMatchClearsIt) {
  MatchWatch watch(3s);
  const auto t0 = Clock::now();
  watch.local_added(endpoint("L1", false), t0);
  watch.remote_discovered(endpoint("R1", true), t0 + 1s);
  EXPECT_EQ(watch.unmatched(), 1u);
  EXPECT_TRUE(watch.overdue(t0 + 3s).empty()) << "known for 2 s only";
  const auto late = watch.overdue(t0 + 4s + 1ms);
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0].local.guid, "L1");
  EXPECT_EQ(late[0].remote.guid, "R1");
  EXPECT_GE(late[0].waited, 3s);
  EXPECT_TRUE(watch.overdue(t0 + 10s).empty()) << "reported once";
  watch.on_match("L1", "R1", true);
  EXPECT_EQ(watch.unmatched(), 0u);
}

TEST(MatchWatch, AMatchInTimeIsNoFaultNorAreIncompatiblePeers) {
  MatchWatch watch(3s);
  const auto t0 = Clock::now();
  watch.local_added(endpoint("L1", false), t0);
  watch.remote_discovered(endpoint("R1", true), t0);
  watch.remote_discovered(endpoint("R2", true, "system/step_done", /*reliable=*/false), t0);  // BE writer
  watch.remote_discovered(endpoint("R3", false), t0);                                          // a reader
  watch.on_match("L1", "R1", true);
  EXPECT_TRUE(watch.overdue(t0 + 1h).empty());
  EXPECT_EQ(watch.unmatched(), 0u);
}

TEST(MatchWatch, AMatchReportedBeforeTheLocalEndpointIsRegisteredStillCounts) {
  // Fast DDS may call on_publication_matched while create_datawriter has not returned yet.
  MatchWatch watch(1s);
  const auto t0 = Clock::now();
  watch.on_match("L1", "R1", true);
  watch.local_added(endpoint("L1", true), t0);
  watch.remote_discovered(endpoint("R1", false), t0);
  EXPECT_TRUE(watch.overdue(t0 + 5s).empty());
}

TEST(MatchWatch, ARecreatedLocalEndpointStartsAfreshAndGonePeersAreForgotten) {
  MatchWatch watch(2s);
  const auto t0 = Clock::now();
  watch.local_added(endpoint("L1", false), t0);
  watch.remote_discovered(endpoint("R1", true), t0);
  watch.remote_discovered(endpoint("Q1", true), t0);  // participant "Q1" prefix "Q1"
  ASSERT_EQ(watch.overdue(t0 + 2s).size(), 2u);
  // The endpoint is re-created: a new GUID, a new clock.
  watch.local_removed("L1");
  watch.local_added(endpoint("L2", false), t0 + 2s);
  EXPECT_TRUE(watch.overdue(t0 + 3s).empty());
  watch.participant_removed("Q1");
  const auto again = watch.overdue(t0 + 4s);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].local.guid, "L2");
  EXPECT_EQ(again[0].remote.guid, "R1");
  EXPECT_EQ(watch.unmatched("L2"), 1u);
  EXPECT_EQ(watch.unmatched("L9"), 0u);
  watch.remote_removed("R1");
  EXPECT_EQ(watch.unmatched(), 0u);
}

}  // namespace
}  // namespace argus::dds
