#include "daemon/report/check_json.hpp"

#include <string>

#include "daemon/report/calibration_json.hpp"
#include "daemon/report/text_table.hpp"

namespace gravitas::daemon::report {

nlohmann::json to_json(const estimator::CheckResult& result) {
  nlohmann::json joints = nlohmann::json::array();
  for (const estimator::JointCheck& c : result.joints) {
    joints.push_back({
        {"joint", c.joint},
        {"checked", c.checked},
        {"passed", c.passed},
        {"cause", std::string(estimator::to_string(c.cause))},
        {"self_test", std::string(estimator::to_string(c.self_test))},
        {"reason", c.reason},
        {"gain_change", number_or_null(c.gain_change)},
        {"offset_change_deg", number_or_null(c.offset_change_deg)},
        {"gravity_change", number_or_null(c.gravity_change)},
        {"friction_n_m", number_or_null(c.friction_n_m)},
        {"residual_fraction", number_or_null(c.residual_fraction)},
        {"referenced", c.referenced},
        {"gain_drift", number_or_null(c.gain_drift)},
        {"offset_drift_deg", number_or_null(c.offset_drift_deg)},
        {"gravity_drift", number_or_null(c.gravity_drift)},
        {"friction_drift", number_or_null(c.friction_drift)},
        {"residual_growth", number_or_null(c.residual_growth)},
        {"max_gain_drift", number_or_null(c.max_gain_drift)},
        {"max_offset_drift_deg", number_or_null(c.max_offset_drift_deg)},
        {"sim_time_s", c.sim_time_s},
    });
  }
  const estimator::QuickCheckOptions& o = result.options;
  return {
      {"kind", "check"},
      {"device", result.device},
      {"seed", result.seed},
      {"status", result.status},
      {"interrupted", result.interrupted},
      {"needs_calibration", result.needs_calibration},
      {"reference", result.reference},
      {"sim_time_s", result.sim_time_s},
      {"wall_time_s", result.wall_time_s},
      {"thresholds",
       {{"max_gain_drift", o.max_gain_drift},
        {"max_offset_drift_deg", o.max_offset_drift_deg},
        {"spread_factor", o.spread_factor},
        {"max_gravity_drift", o.max_gravity_drift},
        {"max_friction_drift", o.max_friction_drift},
        {"max_residual_growth", o.max_residual_growth},
        {"interval_factor", o.interval_factor}}},
      {"joints", joints},
  };
}

std::string render_check_table(const estimator::CheckResult& result) {
  using Align = TextTable::Align;
  std::string out = "check of " + result.device + "  seed " + std::to_string(result.seed) +
                    "  status " + result.status + (result.reference ? " (reference sweep)" : "") +
                    "  needs calibration " + (result.needs_calibration ? "yes" : "no") + "  sim " +
                    format_fixed(result.sim_time_s, 3) + " s  wall " +
                    format_fixed(result.wall_time_s, 3) + " s\n";
  TextTable table;
  table.add_column("joint", Align::kRight);
  table.add_column("verdict", Align::kLeft);
  table.add_column("cause", Align::kLeft);
  table.add_column("gain_drift[%]", Align::kRight);
  table.add_column("offset_drift[deg]", Align::kRight);
  table.add_column("torque_drift[%]", Align::kRight);
  table.add_column("friction_drift[%]", Align::kRight);
  table.add_column("resid_growth", Align::kRight);
  table.add_column("sim[s]", Align::kRight);
  for (const estimator::JointCheck& c : result.joints) {
    std::string cause(estimator::to_string(c.cause));
    if (c.cause == estimator::CheckCause::kSelfTest) {
      cause += "/" + std::string(estimator::to_string(c.self_test));
    }
    table.add_row(
        {std::to_string(c.joint), !c.checked ? "unobservable" : (c.passed ? "passed" : "failed"),
         cause, format_fixed(100.0 * c.gain_drift, 3), format_fixed(c.offset_drift_deg, 3),
         format_fixed(100.0 * c.gravity_drift, 2), format_fixed(100.0 * c.friction_drift, 2),
         format_fixed(c.residual_growth, 2), format_fixed(c.sim_time_s, 2)});
  }
  out += table.render();
  const estimator::QuickCheckOptions& o = result.options;
  out += "thresholds: gain " + format_fixed(100.0 * o.max_gain_drift, 3) + " %, offset " +
         format_fixed(o.max_offset_drift_deg, 3) +
         " deg (or, where wider, the calibration's 95 % half-width or " +
         format_fixed(o.spread_factor, 1) + "x the check's measured spread), torque " +
         format_fixed(100.0 * o.max_gravity_drift, 2) + " %, friction " +
         format_fixed(100.0 * o.max_friction_drift, 2) + " %, residual growth " +
         format_fixed(o.max_residual_growth, 2) + "x\n";
  for (const estimator::JointCheck& c : result.joints) {
    if (!c.reason.empty()) out += "joint " + std::to_string(c.joint) + ": " + c.reason + "\n";
  }
  return out;
}

}  // namespace gravitas::daemon::report
