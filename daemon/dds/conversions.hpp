#pragma once
// Conversions between gravitas' in-process results and their DDS samples.

#include <cstdint>
#include <string>
#include <vector>

#include "daemon/calibration/calibration_version.hpp"
#include "estimator/calibration_result.hpp"
#include "idl/gravitas.h"
#include "idl/ros2_diagnostics.h"

namespace gravitas::daemon::dds {

/// Identifies one cycle of one supervised device.
struct CycleStamp {
  std::string device_id;  ///< the configured id of the device instance (not its model name)
  std::uint64_t cycle = 0;
  std::int64_t stamp_ns = 0;  ///< wall time, ns since the Unix epoch
};

/// The calibration-result sample of a completed cycle.
[[nodiscard]] gravitas::msg::CalibrationResult to_msg(const estimator::CalibrationResult& result,
                                                      const CycleStamp& stamp);

/// The active-calibration sample of a device: the version in effect and its hand-over.
[[nodiscard]] gravitas::msg::ActiveCalibration to_msg(const calibration::Active& active);

/// One progress sample: a point of the parameter evolution of a running cycle.
[[nodiscard]] gravitas::msg::Progress to_msg(const estimator::TracePoint& point,
                                             const CycleStamp& stamp);

/// The ROS 2 DiagnosticArray for these joint verdicts: one status per joint, hardware_id = the
/// device id, estimates, trend and hypotheses as key/values, `stamp_ns` in the header.
[[nodiscard]] diagnostic_msgs::msg::dds_::DiagnosticArray_ to_diagnostics(
    const std::vector<gravitas::msg::JointHealth>& health, std::int64_t stamp_ns);

/// Shortest text that reads back to the same double ("nan" for NaN).
[[nodiscard]] std::string format_number(double value);

}  // namespace gravitas::daemon::dds
