#pragma once
// The human-readable form of one calibration result (`--format table`). Not a contract: scripts
// use the JSON.

#include <string>

#include "estimator/calibration_result.hpp"

namespace gravitas::daemon::report {

/// A header line (device, method, seed, status, times) and one row per joint; reasons follow the
/// table so that a long reason does not widen it.
[[nodiscard]] std::string render_calibration_table(const estimator::CalibrationResult& result);

/// Half the width of a 95 % interval, or NaN when either bound is not available.
[[nodiscard]] double half_width(const estimator::Interval& interval);

}  // namespace gravitas::daemon::report
