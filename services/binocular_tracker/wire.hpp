#pragma once
// The binocular tracker on the wire (idl/gaze.idl, idl/head.idl): the one mapping between the
// core's types and the messages, used by the node and by `argus report gaze`. No DDS entities.

#include <cstdint>
#include <string_view>

#include "argus/msg/gaze.h"
#include "argus/msg/head.h"
#include "services/binocular_tracker/core/gaze_tracker.hpp"

namespace argus::gaze {

[[nodiscard]] msg::GazeStateKind to_msg(GazeState s);
/// "waiting", "saccade", "micro-saccade", "fixation", "pursuit", "vergence" (gaze_state.hpp's names).
[[nodiscard]] std::string_view name_of(msg::GazeStateKind s);

/// The head state as the plant has it (joint positions and rates, lens; focus_m → dioptres,
/// +inf or 0 = 0 dpt). Per-joint at_limit is not on the wire: every joint gets the message's.
[[nodiscard]] dynamics::HeadState from_msg(const msg::HeadState& m);

/// A timed command as a HeadCommand stamped for when it applies (header stamp = c.stamp_ns;
/// seq and frame_id untouched). The mode is joint 0's (the core commands all joints in one
/// mode); focus travels as a distance [m] (0 dpt = +inf).
void to_msg(const TimedHeadCommand& c, msg::HeadCommand& out);

/// The status of one frame with its transition and the counters (header untouched).
void to_msg(const GazeOutput& out, const GazeTrackerCounters& counters, uint64_t commands_sent,
            msg::GazeStatus& m);

}  // namespace argus::gaze
