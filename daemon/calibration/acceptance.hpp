#pragma once
// Which calibrations go to their device. A calibration is handed to the driver and published as
// the active one only when it completed, converged on every observable joint, and passed its own
// checks: no joint's verdict rests on the self-test or on the cycle's own figures (peak current,
// interval widths, finite estimates) at WARN or worse. Drift verdicts do not hold it back: a
// drifted sensor is exactly what a fresh calibration corrects, and the drift stays reported.

#include <string>

#include "diagnostics/health.hpp"
#include "estimator/calibration_result.hpp"

namespace gravitas::daemon::calibration {

/// Why `result`, with the verdict after it, must not go to its device, for people; empty when
/// it may.
[[nodiscard]] std::string refusal(const estimator::CalibrationResult& result,
                                  const diagnostics::DeviceHealth& verdict);

}  // namespace gravitas::daemon::calibration
