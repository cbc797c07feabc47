#pragma once
// The per-joint rows of calibration results as the CLI prints them in csv (`gravitas history`,
// `show`, `calibrate`): the joint's columns, after each command's own context columns.

#include <string>
#include <vector>

#include "daemon/store/records.hpp"
#include "estimator/calibration_result.hpp"

namespace gravitas::daemon::cli {

/// "joint", "status", "gain_deg_per_v", ... "reason".
[[nodiscard]] const std::vector<std::string>& joint_csv_header();
/// The fields of joint_csv_header() for `joint` (csv-quoted).
[[nodiscard]] std::vector<std::string> joint_csv_fields(const estimator::JointResult& joint);

/// The csv header of `gravitas history` (and `show`): the cycle's context, then the joint's.
[[nodiscard]] const std::vector<std::string>& history_csv_header();
[[nodiscard]] std::vector<std::string> history_csv_fields(const store::HistoryRow& row);

/// The history rows of one stored calibration cycle, one per joint (none for a quick check).
[[nodiscard]] std::vector<store::HistoryRow> history_rows(const store::StoredCycle& cycle);

}  // namespace gravitas::daemon::cli
