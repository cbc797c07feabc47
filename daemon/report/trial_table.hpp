#pragma once
// The paper's Table 1 for K seeded trials: for each joint's alpha (gain) and beta (offset), the
// truth and the mean / maximum / minimum / standard deviation of the estimates.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon/report/calibration_json.hpp"
#include "estimator/calibration_result.hpp"

namespace gravitas::daemon::report {

/// Statistics of one parameter over the trials whose estimate is finite (`count` of them).
/// `std` is the sample standard deviation (n - 1), NaN for fewer than two values. `truth` is the
/// mean of the trials' true values (they coincide when the plant's truth does not depend on the
/// seed); `worst_abs_error` is the largest |estimate - that trial's truth|.
struct ParameterStatistics {
  double truth = estimator::kNotAvailable;
  double mean = estimator::kNotAvailable;
  double max = estimator::kNotAvailable;
  double min = estimator::kNotAvailable;
  double std = estimator::kNotAvailable;
  double worst_abs_error = estimator::kNotAvailable;
  int count = 0;
};

struct JointTrialStatistics {
  int joint = 0;  ///< 1-based
  ParameterStatistics gain_deg_per_v;
  ParameterStatistics offset_deg;
};

/// One entry per joint number present in any trial, in increasing joint order.
[[nodiscard]] std::vector<JointTrialStatistics> trial_statistics(
    const std::vector<estimator::CalibrationResult>& trials);

/// Table 1 layout: rows truth, mean, max, min, std, worst |err|, n; two columns per joint
/// (alphaJ [deg/V], betaJ [deg]).
[[nodiscard]] std::string render_trial_table(
    const std::vector<estimator::CalibrationResult>& trials);

/// `{"device", "method", "trials": [calibration JSON...], "statistics": [{"joint",
/// "gain_deg_per_v": {...}, "offset_deg": {...}}]}`; statistics keys are the field names above.
[[nodiscard]] nlohmann::json trials_to_json(const std::vector<estimator::CalibrationResult>& trials,
                                            const JsonOptions& options = {});

}  // namespace gravitas::daemon::report
