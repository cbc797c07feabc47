#pragma once
// JSON forms of the stored records, as the CLI prints them (docs/STORE.md). A history row is the
// calibration JSON of one joint (daemon/report) plus its cycle's context.

#include <nlohmann/json.hpp>
#include <string>

#include "daemon/store/drift.hpp"
#include "daemon/store/records.hpp"

namespace gravitas::daemon::cli {

[[nodiscard]] nlohmann::json history_row_to_json(const store::HistoryRow& row);
/// Appends the compact text of history_row_to_json(row) (same keys, same values) without
/// building a JSON object: printing a year of history is then several times faster.
void append_history_row_json(std::string& out, const store::HistoryRow& row);
[[nodiscard]] nlohmann::json fault_to_json(const store::FaultEvent& event);
[[nodiscard]] nlohmann::json verdict_to_json(const store::HealthVerdict& verdict);
[[nodiscard]] nlohmann::json drift_to_json(const store::DriftTrend& trend);
/// The calibration JSON of the cycle (trace included when requested) plus `cycle`, `device_id`,
/// `started_at`, `ended_at`, `run`, `settings`, `trace_dropped` and its `verdicts`.
[[nodiscard]] nlohmann::json stored_cycle_to_json(const store::StoredCycle& cycle,
                                                  const std::vector<store::HealthVerdict>& verdicts,
                                                  bool include_trace);

}  // namespace gravitas::daemon::cli
