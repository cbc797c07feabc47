#pragma once
// The calibration JSON ("One-shot command"): a stable contract shared by
// `gravitas calibrate --format json`, `gravitas show --format json`, the history store and DDS
// consumers. Keys and units are spelled out in docs/STORE.md; never rename one, only add.
//
// Numbers that are not available (NaN, and the non-finite values JSON cannot carry) are written
// as null and read back as NaN. Intervals are two-element arrays [low, high].

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimator/calibration_result.hpp"

namespace gravitas::daemon::report {

struct JsonOptions {
  /// Write the `trace` list (the data of the paper's Figure 1). It can hold thousands of points;
  /// callers printing a summary leave it out.
  bool include_trace = true;
};

[[nodiscard]] nlohmann::json joint_to_json(const estimator::JointResult& joint);
[[nodiscard]] nlohmann::json trace_point_to_json(const estimator::TracePoint& point);
[[nodiscard]] nlohmann::json to_json(const estimator::CalibrationResult& result,
                                     const JsonOptions& options = {});

/// The gravity-compensation model as JSON: [{"joint", "direction": [x, y, z],
/// "first_moment_kg_m"}, ...] (the `gravity_model` key of to_json; the store keeps it as text).
[[nodiscard]] nlohmann::json gravity_model_to_json(
    const std::vector<estimator::GravityTerm>& terms);
/// Inverse of gravity_model_to_json; throws std::invalid_argument naming `where` and the key.
[[nodiscard]] std::vector<estimator::GravityTerm> gravity_model_from_json(
    const nlohmann::json& value, const std::string& where);

/// Inverse of joint_to_json. The keys the contract names are required; later additions default
/// to "not available". Throws std::invalid_argument naming the offending key on bad input.
[[nodiscard]] estimator::JointResult joint_from_json(const nlohmann::json& object);
[[nodiscard]] estimator::TracePoint trace_point_from_json(const nlohmann::json& object);
/// Inverse of to_json; a missing `trace` reads as an empty trace.
[[nodiscard]] estimator::CalibrationResult calibration_from_json(const nlohmann::json& object);

/// A number as JSON: null when not finite.
[[nodiscard]] nlohmann::json number_or_null(double value);

}  // namespace gravitas::daemon::report
