#include "daemon/cli/record_json.hpp"

#include <charconv>
#include <cmath>
#include <string_view>

#include "daemon/cli/output_format.hpp"
#include "daemon/report/calibration_json.hpp"
#include "estimator/joint_status.hpp"

namespace gravitas::daemon::cli {

using nlohmann::json;
using report::number_or_null;

namespace {

json optional_id(const std::optional<std::int64_t>& id) { return id ? json(*id) : json(nullptr); }

json optional_number(const std::optional<double>& value) {
  return value ? number_or_null(*value) : json(nullptr);
}

void append_string(std::string& out, std::string_view text) {
  // As nlohmann::json writes strings: escapes for quotes, backslashes and control characters,
  // UTF-8 passed through; invalid UTF-8 becomes U+FFFD (error_handler_t::replace).
  out += '"';
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
      ++i;
    } else if (c < 0x20) {
      static constexpr char kHex[] = "0123456789abcdef";
      switch (c) {
        case '\b':
          out += "\\b";
          break;
        case '\f':
          out += "\\f";
          break;
        case '\n':
          out += "\\n";
          break;
        case '\r':
          out += "\\r";
          break;
        case '\t':
          out += "\\t";
          break;
        default:
          out += "\\u00";
          out += kHex[c >> 4];
          out += kHex[c & 0xf];
      }
      ++i;
    } else if (c < 0x80) {
      out += static_cast<char>(c);
      ++i;
    } else {
      const std::size_t length = c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : c >= 0xc0 ? 2 : 0;
      bool valid = length > 0 && c < 0xf5 && i + length <= text.size();
      for (std::size_t k = 1; valid && k < length; ++k) {
        valid = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
      }
      if (valid) {
        out.append(text.substr(i, length));
        i += length;
      } else {
        out += "\xef\xbf\xbd";
        ++i;
      }
    }
  }
  out += '"';
}

void append_number(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  const std::string_view text(buffer, static_cast<std::size_t>(result.ptr - buffer));
  out += text;
  if (text.find_first_of(".e") == std::string_view::npos) {
    out += ".0";  // stays a floating-point number for readers that care
  }
}

void append_key(std::string& out, std::string_view key) {
  out += out.back() == '{' ? "\"" : ",\"";
  out += key;
  out += "\":";
}

void append_interval(std::string& out, const estimator::Interval& interval) {
  out += '[';
  append_number(out, interval[0]);
  out += ',';
  append_number(out, interval[1]);
  out += ']';
}

void number_field(std::string& out, std::string_view key, double value) {
  append_key(out, key);
  append_number(out, value);
}

void string_field(std::string& out, std::string_view key, std::string_view text) {
  append_key(out, key);
  append_string(out, text);
}

void interval_field(std::string& out, std::string_view key, const estimator::Interval& interval) {
  append_key(out, key);
  append_interval(out, interval);
}

}  // namespace

void append_history_row_json(std::string& out, const store::HistoryRow& row) {
  const auto& r = row.result;
  // Keys in the byte order nlohmann::json uses, so both writers give the same object.
  out += '{';
  string_field(out, "cause", estimator::to_string(r.cause));
  number_field(out, "converged_after_s", r.converged_after_s);
  number_field(out, "coulomb_friction_n_m", r.coulomb_friction_n_m);
  append_key(out, "cycle");
  out += std::to_string(row.cycle);
  string_field(out, "cycle_status", row.cycle_status);
  string_field(out, "device", row.model);
  string_field(out, "device_id", row.device_id);
  interval_field(out, "gain_ci95_deg_per_v", r.gain_ci95_deg_per_v);
  number_field(out, "gain_deg_per_v", r.gain_deg_per_v);
  number_field(out, "gravity_moment_n_m", r.gravity_moment_n_m);
  number_field(out, "inertia_kg_m2", r.inertia_kg_m2);
  append_key(out, "joint");
  out += std::to_string(r.joint);
  string_field(out, "kind", estimator::to_string(row.kind));
  number_field(out, "max_current_fraction", r.max_current_fraction);
  string_field(out, "method", row.method);
  interval_field(out, "offset_ci95_deg", r.offset_ci95_deg);
  number_field(out, "offset_deg", r.offset_deg);
  append_key(out, "polynomial");
  out += '[';
  for (std::size_t i = 0; i < r.polynomial.size(); ++i) {
    if (i > 0) {
      out += ',';
    }
    append_number(out, r.polynomial[i]);
  }
  out += ']';
  string_field(out, "reason", r.reason);
  number_field(out, "reversal_distortion", r.reversal_distortion);
  append_key(out, "started_at");
  if (std::isfinite(row.started_unix_s)) {
    append_string(out, iso_time(row.started_unix_s));
  } else {
    out += "null";
  }
  number_field(out, "started_unix_s", row.started_unix_s);
  string_field(out, "status", estimator::joint_status_name(r.status));
  number_field(out, "torque_residual_rms_n_m", r.torque_residual_rms_n_m);
  number_field(out, "true_gain_deg_per_v", r.true_gain_deg_per_v);
  number_field(out, "true_offset_deg", r.true_offset_deg);
  number_field(out, "viscous_friction_n_m_s_per_rad", r.viscous_friction_n_m_s_per_rad);
  out += '}';
}

json history_row_to_json(const store::HistoryRow& row) {
  json object = report::joint_to_json(row.result);
  object["cycle"] = row.cycle;
  object["device_id"] = row.device_id;
  object["device"] = row.model;
  object["method"] = row.method;
  object["cycle_status"] = row.cycle_status;
  object["kind"] = estimator::to_string(row.kind);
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
          {"cleared_cycle", optional_id(event.cleared_cycle)},
          {"cleared_reason",
           event.cleared_reason.empty() ? json(nullptr) : json(event.cleared_reason)}};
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
          {"recent", number_or_null(trend.recent)},
          {"recent_count", trend.recent_count},
          {"change", number_or_null(trend.change)},
          {"sigma", number_or_null(trend.sigma)},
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
  object["kind"] = estimator::to_string(cycle.kind);
  if (cycle.kind == store::CycleKind::kCheck) {
    object["check"] = cycle.check_joints;
  }
  if (cycle.pace.is_object()) {
    object["pace"] = cycle.pace;  // as stored: the paced loop's figures (docs/REALTIME.md)
  }
  json list = json::array();
  for (const auto& verdict : verdicts) {
    list.push_back(verdict_to_json(verdict));
  }
  object["verdicts"] = std::move(list);
  return object;
}

}  // namespace gravitas::daemon::cli
