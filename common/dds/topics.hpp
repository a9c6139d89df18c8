#pragma once
// Topic names and the DDS type names that travel on them: the one list (README mirrors it).
// A service takes its topic names from config; these are the defaults and the fixed names.

#include <string>

namespace argus::topics {

/// The CameraInfo topic beside an image topic: "head/left/image" → "head/left/camera_info"
/// (a topic without '/' → "camera_info"). The camera publishes there, consumers read there.
[[nodiscard]] inline std::string camera_info_sibling(const std::string& image_topic) {
  const auto slash = image_topic.rfind('/');
  return slash == std::string::npos ? "camera_info" : image_topic.substr(0, slash) + "/camera_info";
}

// sensor.idl
inline constexpr const char* kCameraImage = "camera/image";             // argus::msg::Image
inline constexpr const char* kCameraInfo = "camera/camera_info";        // argus::msg::CameraInfo
// vehicle.idl
inline constexpr const char* kVehicleState = "vehicle/state";           // argus::msg::VehicleState
inline constexpr const char* kNavCommand = "vehicle/nav_command";       // argus::msg::NavCommand
inline constexpr const char* kMissionEvent = "vehicle/mission_event";   // argus::msg::MissionEvent
// head.idl
inline constexpr const char* kHeadState = "head/state";                 // argus::msg::HeadState
inline constexpr const char* kHeadCommand = "head/command";             // argus::msg::HeadCommand
inline constexpr const char* kHeadLeftImage = "head/left/image";        // argus::msg::Image
inline constexpr const char* kHeadRightImage = "head/right/image";      // argus::msg::Image
// navigation.idl
inline constexpr const char* kNavDiagnostics = "nav/diagnostics";       // argus::msg::NavDiagnostics
// surveillance.idl
inline constexpr const char* kSurveillanceTracks = "surveillance/tracks";          // argus::msg::TrackList
inline constexpr const char* kSurveillanceZoneEvent = "surveillance/zone_event";   // argus::msg::ZoneEvent
// gaze.idl (and head.idl, sensor.idl)
inline constexpr const char* kGazeStatus = "gaze/status";               // argus::msg::GazeStatus
inline constexpr const char* kGazeFovea = "gaze/fovea";                 // argus::msg::Image (left | right crop)
// truth.idl (synthetic world ground truth)
inline constexpr const char* kTruthPeople = "truth/people";             // argus::msg::PeopleTruth
inline constexpr const char* kTruthTarget = "truth/target";             // argus::msg::TargetTruth
// system.idl
inline constexpr const char* kServiceStatus = "system/status";          // argus::msg::ServiceStatus
inline constexpr const char* kStepDone = "system/step_done";            // argus::msg::StepDone
inline constexpr const char* kRecordTrigger = "system/record_trigger";  // argus::msg::RecordTrigger
inline constexpr const char* kClock = "system/clock";                   // argus::msg::Clock

}  // namespace argus::topics

namespace argus::type_names {

inline constexpr const char* kImage = "argus::msg::Image";
inline constexpr const char* kCameraInfo = "argus::msg::CameraInfo";
inline constexpr const char* kStereoFrame = "argus::msg::StereoFrame";
inline constexpr const char* kVehicleState = "argus::msg::VehicleState";
inline constexpr const char* kNavCommand = "argus::msg::NavCommand";
inline constexpr const char* kMissionEvent = "argus::msg::MissionEvent";
inline constexpr const char* kHeadState = "argus::msg::HeadState";
inline constexpr const char* kHeadCommand = "argus::msg::HeadCommand";
inline constexpr const char* kNavDiagnostics = "argus::msg::NavDiagnostics";
inline constexpr const char* kTrackList = "argus::msg::TrackList";
inline constexpr const char* kZoneEvent = "argus::msg::ZoneEvent";
inline constexpr const char* kGazeStatus = "argus::msg::GazeStatus";
inline constexpr const char* kPeopleTruth = "argus::msg::PeopleTruth";
inline constexpr const char* kTargetTruth = "argus::msg::TargetTruth";
inline constexpr const char* kServiceStatus = "argus::msg::ServiceStatus";
inline constexpr const char* kStepDone = "argus::msg::StepDone";
inline constexpr const char* kRecordTrigger = "argus::msg::RecordTrigger";
inline constexpr const char* kClock = "argus::msg::Clock";

}  // namespace argus::type_names
