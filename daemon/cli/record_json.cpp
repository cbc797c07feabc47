#include "daemon/cli/record_json.hpp"

#include "daemon/cli/output_format.hpp"
#include "daemon/report/calibration_json.hpp"

namespace gravitas::daemon::cli {

using nlohmann::json;
using report::number_or_null;

namespace {

json optional_id(const std::optional<std::int64_t>& id) { return id ? json(*id) : json(nullptr); }

json optional_number(const std::optional<double>& value) {
  return value ? number_or_null(*value) : json(nullptr);
}

}  // namespace

json history_row_to_json(const store::HistoryRow& row) {
  json object = report::joint_to_json(row.result);
  object["cycle"] = row.cycle;
  object["device_id"] = row.device_id;
  object["device"] = row.model;
  object["method"] = row.method;
  object["cycle_status"] = row.cycle_status;
  object["started_at"] = json_time(row.started_unix_s);
  object["started_unix_s"] = number_or_null(row.started_unix_s);
  return object;
}

json fault_to_json(const store::FaultEvent& event) {
  return {{"id", event.id},
          {"device_id", event.device_id},
          {"joint", event.joint},
          {"kind", event.kind},
          {"severity", store::severity_name(event.severity)},
          {"confidence", number_or_null(event.confidence)},
          {"evidence", event.evidence},
          {"open", event.is_open()},
          {"opened_at", json_time(event.opened_unix_s)},
          {"opened_unix_s", number_or_null(event.opened_unix_s)},
          {"opened_cycle", optional_id(event.opened_cycle)},
          {"escalated_at", json_time(event.escalated_unix_s)},
          {"escalated_unix_s", optional_number(event.escalated_unix_s)},
          {"cleared_at", json_time(event.cleared_unix_s)},
          {"cleared_unix_s", optional_number(event.cleared_unix_s)},
          {"cleared_cycle", optional_id(event.cleared_cycle)}};
}

json verdict_to_json(const store::HealthVerdict& verdict) {
  json hypotheses = json::array();
  for (const auto& hypothesis : verdict.hypotheses) {
    hypotheses.push_back(
        {{"kind", hypothesis.kind}, {"confidence", number_or_null(hypothesis.confidence)}});
  }
  return {{"id", verdict.id},
          {"device_id", verdict.device_id},
          {"cycle", optional_id(verdict.cycle)},
          {"time_at", json_time(verdict.time_unix_s)},
          {"time_unix_s", number_or_null(verdict.time_unix_s)},
          {"joint", verdict.joint},
          {"severity", store::severity_name(verdict.severity)},
          {"hypotheses", std::move(hypotheses)},
          {"evidence", verdict.evidence},
          {"trend", verdict.trend},
          {"message", verdict.message}};
}

json drift_to_json(const store::DriftTrend& trend) {
  return {{"device_id", trend.device_id},
          {"joint", trend.joint},
          {"parameter", store::drift_parameter_name(trend.parameter)},
          {"field", store::drift_parameter_field(trend.parameter)},
          {"count", trend.count},
          {"first_at", json_time(trend.first_unix_s)},
          {"baseline", number_or_null(trend.baseline)},
          {"baseline_std", number_or_null(trend.baseline_std)},
          {"baseline_count", trend.baseline_count},
          {"baseline_until_at", json_time(trend.baseline_until_unix_s)},
          {"latest", number_or_null(trend.latest)},
          {"latest_ci95_half_width", number_or_null(trend.latest_ci95_half_width)},
          {"latest_at", json_time(trend.latest_unix_s)},
          {"latest_unix_s", number_or_null(trend.latest_unix_s)},
          {"latest_cycle", trend.count > 0 ? json(trend.latest_cycle) : json(nullptr)},
          {"change", number_or_null(trend.change)},
          {"noise", number_or_null(trend.noise)},
          {"z", number_or_null(trend.z)},
          {"beyond_noise", trend.beyond_noise},
          {"slope_per_day", number_or_null(trend.slope_per_day)},
          {"slope_stderr_per_day", number_or_null(trend.slope_stderr_per_day)},
          {"drifting", trend.drifting},
          {"drift_onset_at", json_time(trend.drift_onset_unix_s)},
          {"drift_onset_unix_s", optional_number(trend.drift_onset_unix_s)}};
}

json stored_cycle_to_json(const store::StoredCycle& cycle,
                          const std::vector<store::HealthVerdict>& verdicts, bool include_trace) {
  json object = report::to_json(cycle.result, {.include_trace = include_trace});
  object["cycle"] = cycle.id;
  object["device_id"] = cycle.device_id;
  object["started_at"] = json_time(cycle.started_unix_s);
  object["started_unix_s"] = number_or_null(cycle.started_unix_s);
  object["ended_at"] = json_time(cycle.ended_unix_s);
  object["ended_unix_s"] = number_or_null(cycle.ended_unix_s);
  object["run"] = optional_id(cycle.run);
  object["settings"] = cycle.settings;
  object["trace_dropped"] = cycle.trace_dropped;
  json list = json::array();
  for (const auto& verdict : verdicts) {
    list.push_back(verdict_to_json(verdict));
  }
  object["verdicts"] = std::move(list);
  return object;
}

}  // namespace gravitas::daemon::cli
