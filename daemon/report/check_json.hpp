#pragma once
// The quick check's JSON and table (`gravitas check`). Keys are a contract like the calibration
// JSON's (docs/ESTIMATOR.md, "The quick check", lists them); never rename one, only add. Numbers
// that are not available are written as null.

#include <nlohmann/json.hpp>
#include <string>

#include "estimator/quick_check.hpp"

namespace gravitas::daemon::report {

[[nodiscard]] nlohmann::json to_json(const estimator::CheckResult& result);
[[nodiscard]] std::string render_check_table(const estimator::CheckResult& result);

}  // namespace gravitas::daemon::report
