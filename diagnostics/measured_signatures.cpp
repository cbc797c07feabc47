#include "diagnostics/measured_signatures.hpp"

namespace gravitas::diagnostics {
namespace {

struct Row {
  const char* kind;
  int joint;
  double shift[2][kFeatureCount];
};

// Measured on the simulated two-link with:
//   gravitas-harness signatures --device two-link --healthy-seeds 12 --fault-seeds 6 --jobs 2
// (estimator: every gain run from rest, batch fit from 7 s, no warm-up run, one friction period
// per speed, the antagonism test and the backlash probe; plant with the six-stage integrator and
// the ziggurat noise; 2026-12-16, fourth session).
// Each row: kind, faulty joint, then per joint the standardised shift of every feature
// (gain_deg_per_v, offset_deg, gravity_moment_n_m, inertia_kg_m2, coulomb_friction_n_m,
// viscous_friction_n_m_s_per_rad, log_torque_residual, converged_after_s, log_reversal_distortion).
// A 0 is a feature that did not vary over the healthy seeds (no scale to standardise by).
// Re-measure after any change to the estimator or the plant, and paste the output here.
constexpr Row kTwoLink[] = {
    {"sensor_gain",
     1,
     {{-90, -0.0464, -0.69, -0.52, 6.46, -0.523, 0.138, 0, 0.264},
      {-0.279, -0.125, 0.0477, 0.165, -0.39, -0.256, -0.108, -0.366, -0.17}}},
    {"sensor_gain",
     2,
     {{0.0349, -0.00344, 0.0604, -0.371, -0.292, -0.357, 0.039, 0, 0.0392},
      {-110, -0.203, -0.589, 0.34, 0.567, -1.96, -0.166, -0.366, 0.742}}},
    {"sensor_offset",
     1,
     {{0.0373, 138, 0.168, -0.309, -3.54, -0.342, 0.031, 0, 0.0298},
      {-0.321, -0.164, 0.145, 0.199, -0.416, -0.28, -0.128, -0.366, 0.409}}},
    {"sensor_offset",
     2,
     {{0.0349, -0.0356, 0.0604, -0.371, -0.292, -0.357, 0.039, 0, 0.0392},
      {-0.321, 92.9, 0.144, 0.198, -0.432, -0.28, -0.142, -0.366, 0.407}}},
    {"sensor_noise",
     1,
     {{-1.06, 0.03, 0.96, -9.66, -4.15, -4.46, 36.6, 0, 53.8},
      {-0.298, -0.124, 0.0532, 0.155, -0.408, -0.251, -0.0901, -0.366, -0.297}}},
    {"sensor_noise",
     2,
     {{0.0349, 1.11, 0.0604, -0.371, -0.292, -0.357, 0.039, 0, 0.0392},
      {0.628, -4.33, -3.42, 2.16, -2.27, -2.69, 34.4, -2.95, 37}}},
    {"tendon_slack",
     1,
     {{0.0146, -0.0472, 0.091, -0.397, -0.288, -0.311, 0.00105, 0, 39},
      {-0.28, -0.129, 0.0418, 0.153, -0.365, -0.246, -0.121, -0.366, -0.263}}},
    {"tendon_slack",
     2,
     {{0.0349, -0.034, 0.0604, -0.371, -0.292, -0.357, 0.039, 0, 0.0392},
      {-0.279, -0.159, 0.0349, 0.155, -0.389, -0.267, -0.114, -0.366, 112}}},
    {"tendon_stiffness",
     1,
     {{0.954, 3.2, -3.93, -4.42, 4.58, 7.67, 0.0154, 0, -5.55},
      {-0.291, -2.32, 0.0514, 0.153, -0.387, -0.244, -0.113, -0.366, -0.245}}},
    {"tendon_stiffness",
     2,
     {{0.0349, -0.595, 0.0604, -0.371, -0.292, -0.357, 0.039, 0, 0.0392},
      {-0.384, 1.99, 0.671, -5.76, -0.58, 9.71, 5.24, -0.366, -5.9}}},
    {"tendon_friction",
     1,
     {{0.239, -0.129, -0.118, -0.341, 120, 3.86, 0.26, 0, 0.372},
      {-0.24, -0.0545, -0.0511, 0.112, -0.426, -0.174, -0.06, -0.366, -0.78}}},
    {"tendon_friction",
     2,
     {{0.0349, -0.128, 0.0604, -0.371, -0.292, -0.357, 0.039, 0, 0.0392},
      {-0.407, 0.183, 0.286, -0.859, 88, 27.7, 2.94, -0.366, 3.02}}},
    {"motor_torque",
     1,
     {{0.0792, 198, 8.64e+03, 86, 144, 2.44, 1.92, 0, 2.75},
      {-0.293, -134, 0.0839, 0.162, -0.431, -0.279, -0.0826, -0.366, 0.0176}}},
    {"motor_torque",
     2,
     {{0.0349, -213, 0.0604, -0.371, -0.292, -0.357, 0.039, 0, 0.0392},
      {-0.269, 144, 5.59e+03, 44.6, 101, 18.5, 4.38, -0.581, 1.64}}},
};

}  // namespace

std::vector<Signature> measured_two_link_signatures() {
  std::vector<Signature> out;
  for (const Row& r : kTwoLink) {
    Signature s;
    s.kind = r.kind;
    s.joint = r.joint;
    for (const auto& joint : r.shift) {
      std::array<double, kFeatureCount> row{};
      for (std::size_t f = 0; f < kFeatureCount; ++f) row[f] = joint[f];
      s.shift.push_back(row);
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace gravitas::diagnostics
