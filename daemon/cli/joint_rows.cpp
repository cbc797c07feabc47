#include "daemon/cli/joint_rows.hpp"

#include "daemon/cli/output_format.hpp"
#include "estimator/joint_status.hpp"

namespace gravitas::daemon::cli {

const std::vector<std::string>& joint_csv_header() {
  static const std::vector<std::string> header{"joint",
                                               "status",
                                               "gain_deg_per_v",
                                               "gain_ci95_low_deg_per_v",
                                               "gain_ci95_high_deg_per_v",
                                               "offset_deg",
                                               "offset_ci95_low_deg",
                                               "offset_ci95_high_deg",
                                               "converged_after_s",
                                               "gravity_moment_n_m",
                                               "inertia_kg_m2",
                                               "coulomb_friction_n_m",
                                               "viscous_friction_n_m_s_per_rad",
                                               "torque_residual_rms_n_m",
                                               "max_current_fraction",
                                               "reversal_distortion",
                                               "true_gain_deg_per_v",
                                               "true_offset_deg",
                                               "polynomial",
                                               "reason"};
  return header;
}

std::vector<std::string> joint_csv_fields(const estimator::JointResult& r) {
  std::string polynomial;
  for (const double coefficient : r.polynomial) {
    polynomial += (polynomial.empty() ? "" : " ") + csv_number(coefficient);
  }
  return {std::to_string(r.joint),
          std::string(estimator::joint_status_name(r.status)),
          csv_number(r.gain_deg_per_v),
          csv_number(r.gain_ci95_deg_per_v[0]),
          csv_number(r.gain_ci95_deg_per_v[1]),
          csv_number(r.offset_deg),
          csv_number(r.offset_ci95_deg[0]),
          csv_number(r.offset_ci95_deg[1]),
          csv_number(r.converged_after_s),
          csv_number(r.gravity_moment_n_m),
          csv_number(r.inertia_kg_m2),
          csv_number(r.coulomb_friction_n_m),
          csv_number(r.viscous_friction_n_m_s_per_rad),
          csv_number(r.torque_residual_rms_n_m),
          csv_number(r.max_current_fraction),
          csv_number(r.reversal_distortion),
          csv_number(r.true_gain_deg_per_v),
          csv_number(r.true_offset_deg),
          csv_text(polynomial),
          csv_text(r.reason)};
}

const std::vector<std::string>& history_csv_header() {
  static const std::vector<std::string> header = [] {
    std::vector<std::string> columns{"cycle",  "started_at", "started_unix_s", "device_id",
                                     "device", "method",     "cycle_status"};
    columns.insert(columns.end(), joint_csv_header().begin(), joint_csv_header().end());
    return columns;
  }();
  return header;
}

std::vector<std::string> history_csv_fields(const store::HistoryRow& row) {
  std::vector<std::string> fields{
      std::to_string(row.cycle), iso_time(row.started_unix_s), csv_number(row.started_unix_s),
      csv_text(row.device_id),   csv_text(row.model),          csv_text(row.method),
      csv_text(row.cycle_status)};
  const auto joint = joint_csv_fields(row.result);
  fields.insert(fields.end(), joint.begin(), joint.end());
  return fields;
}

std::vector<store::HistoryRow> history_rows(const store::StoredCycle& cycle) {
  std::vector<store::HistoryRow> rows;
  if (cycle.kind != store::CycleKind::kCalibration) {
    return rows;
  }
  for (const auto& joint : cycle.result.joints) {
    rows.push_back({.cycle = cycle.id,
                    .device_id = cycle.device_id,
                    .model = cycle.result.device,
                    .started_unix_s = cycle.started_unix_s,
                    .cycle_status = cycle.result.status,
                    .method = cycle.result.method,
                    .kind = cycle.kind,
                    .result = joint});
  }
  return rows;
}

}  // namespace gravitas::daemon::cli
