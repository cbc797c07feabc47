#include "daemon/report/calibration_table.hpp"

#include <cmath>
#include <string>

#include "daemon/report/text_table.hpp"
#include "estimator/joint_status.hpp"

namespace gravitas::daemon::report {

double half_width(const estimator::Interval& interval) { return 0.5 * (interval[1] - interval[0]); }

std::string render_calibration_table(const estimator::CalibrationResult& result) {
  using Align = TextTable::Align;
  std::string out = "device " + result.device + "  method " +
                    (result.method.empty() ? std::string("-") : result.method) + "  seed " +
                    std::to_string(result.seed) + "  status " + result.status + "  sim " +
                    format_fixed(result.sim_time_s, 3) + " s  wall " +
                    format_fixed(result.wall_time_s, 3) + " s\n";
  TextTable table;
  table.add_column("joint", Align::kRight);
  table.add_column("status", Align::kLeft);
  table.add_column("gain[deg/V]", Align::kRight);
  table.add_column("+/-95%", Align::kRight);
  table.add_column("offset[deg]", Align::kRight);
  table.add_column("+/-95%", Align::kRight);
  table.add_column("conv[s]", Align::kRight);
  table.add_column("mlg[Nm]", Align::kRight);
  table.add_column("inertia[kgm2]", Align::kRight);
  table.add_column("coulomb[Nm]", Align::kRight);
  table.add_column("viscous[Nms/rad]", Align::kRight);
  table.add_column("resid[Nm]", Align::kRight);
  table.add_column("true_gain", Align::kRight);
  table.add_column("true_offset", Align::kRight);
  for (const auto& joint : result.joints) {
    table.add_row(
        {std::to_string(joint.joint), std::string(estimator::joint_status_name(joint.status)),
         format_fixed(joint.gain_deg_per_v, 4),
         format_fixed(half_width(joint.gain_ci95_deg_per_v), 4), format_fixed(joint.offset_deg, 4),
         format_fixed(half_width(joint.offset_ci95_deg), 4),
         format_fixed(joint.converged_after_s, 2), format_fixed(joint.gravity_moment_n_m, 5),
         format_fixed(joint.inertia_kg_m2, 6), format_fixed(joint.coulomb_friction_n_m, 5),
         format_fixed(joint.viscous_friction_n_m_s_per_rad, 6),
         format_fixed(joint.torque_residual_rms_n_m, 6), format_fixed(joint.true_gain_deg_per_v, 4),
         format_fixed(joint.true_offset_deg, 4)});
  }
  out += table.render();
  for (const auto& joint : result.joints) {
    if (!joint.reason.empty()) {
      out += "joint " + std::to_string(joint.joint) + ": " + joint.reason + "\n";
    }
  }
  return out;
}

}  // namespace gravitas::daemon::report
