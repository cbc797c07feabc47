#pragma once
// DDS topic names: contracts shared by the daemon, the CLI, the harness and any DDS
// application that reads gravitas.

namespace gravitas::daemon::dds {

inline constexpr const char* kHealthTopic = "gravitas/health";
inline constexpr const char* kCalibrationResultTopic = "gravitas/calibration_result";
/// The calibration each device uses now, with its version (keyed by device, TRANSIENT_LOCAL).
inline constexpr const char* kActiveCalibrationTopic = "gravitas/active_calibration";
inline constexpr const char* kProgressTopic = "gravitas/progress";
inline constexpr const char* kCommandRequestTopic = "gravitas/command/request";
inline constexpr const char* kCommandReplyTopic = "gravitas/command/reply";
/// ROS 2 maps its topic /diagnostics to the DDS topic rt/diagnostics.
inline constexpr const char* kDiagnosticsTopic = "rt/diagnostics";

}  // namespace gravitas::daemon::dds
