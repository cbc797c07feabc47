#pragma once
// The DDS form of a device's health (gravitas::msg::JointHealth, one sample per joint): a mapping
// of the domain verdict (diagnostics::DeviceHealth) and the estimates it rests on, at the edge.

#include <cstdint>
#include <string_view>
#include <vector>

#include "diagnostics/health.hpp"
#include "estimator/calibration_result.hpp"
#include "idl/gravitas.h"

namespace gravitas::daemon::dds {

/// Where a verdict comes from: the device model, the daemon's cycle and when it was made.
struct HealthStamp {
  std::string_view model;  ///< the model's name (the result's `device`, or the configured model)
  std::uint64_t cycle = 0;
  std::int64_t stamp_ns = 0;  ///< wall time, ns since the Unix epoch
};

/// One JointHealth per joint of `health`: its level, message, hypotheses and trend; the
/// estimates, calibration status and failure cause of the same joint in `results` (none, status
/// "error" and cause "none" for a joint without one); `store_state` the history store's state.
[[nodiscard]] std::vector<gravitas::msg::JointHealth> to_msg(
    const diagnostics::DeviceHealth& health, const HealthStamp& stamp,
    const std::vector<estimator::JointResult>& results, std::string_view store_state);

/// The level of a wire sample's byte by name ("OK" ... "STALE"; "UNKNOWN" past STALE).
[[nodiscard]] std::string_view level_name(std::uint8_t level);

}  // namespace gravitas::daemon::dds
