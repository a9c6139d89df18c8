#pragma once
// Topic names and the DDS type names that travel on them: the one list (README mirrors it).
// A service takes its topic names from config; these are the defaults and the fixed names.

namespace argus::topics {

// sensor.idl
inline constexpr const char* kCameraImage = "camera/image";             // argus::msg::Image
inline constexpr const char* kCameraInfo = "camera/camera_info";        // argus::msg::CameraInfo
// system.idl
inline constexpr const char* kServiceStatus = "system/status";          // argus::msg::ServiceStatus
inline constexpr const char* kStepDone = "system/step_done";            // argus::msg::StepDone
inline constexpr const char* kClock = "system/clock";                   // argus::msg::Clock

}  // namespace argus::topics

namespace argus::type_names {

inline constexpr const char* kImage = "argus::msg::Image";
inline constexpr const char* kCameraInfo = "argus::msg::CameraInfo";
inline constexpr const char* kStereoFrame = "argus::msg::StereoFrame";
inline constexpr const char* kServiceStatus = "argus::msg::ServiceStatus";
inline constexpr const char* kStepDone = "argus::msg::StepDone";
inline constexpr const char* kClock = "argus::msg::Clock";

}  // namespace argus::type_names
