#pragma once
// The surveillance tracker's results on the wire (idl/surveillance.idl) and back: the one
// mapping, used by the node (to_msg) and by `argus report tracks` (from_msg). No DDS entities.

#include <string>

#include "argus/msg/surveillance.h"
#include "services/surveillance_tracker/core/types.hpp"

namespace argus::surveillance {

/// The wire's track list from the core's frame result (header untouched). At most
/// msg::TRACKS_MAX tracks, in id order; the rest are counted in tracks_dropped.
void to_msg(const FrameResult& r, msg::TrackList& out);
/// The wire's zone event (header untouched); `area_name` from the config, cut to the IDL bound.
void to_msg(const ZoneEvent& e, const std::string& area_name, msg::ZoneEvent& out);

/// A track as the core had it (blob_index is not on the wire: -1).
[[nodiscard]] Track from_msg(const msg::Track& m);
/// A zone event as the core had it, stamped with the message header's stamp.
[[nodiscard]] ZoneEvent from_msg(const msg::ZoneEvent& m);

}  // namespace argus::surveillance
