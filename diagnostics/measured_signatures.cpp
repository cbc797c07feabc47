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
// (estimator with the warm-up gain phase, the antagonism test and the backlash probe; plant with
// the six-stage integrator and the ziggurat noise, 2026-12-16, third session).
// Each row: kind, faulty joint, then per joint the standardised shift of every feature
// (gain_deg_per_v, offset_deg, gravity_moment_n_m, inertia_kg_m2, coulomb_friction_n_m,
// viscous_friction_n_m_s_per_rad, log_torque_residual, converged_after_s, log_reversal_distortion).
// Re-measure after any change to the estimator or the plant, and paste the output here.
constexpr Row kTwoLink[] = {
    {"sensor_gain",
     1,
     {{-93.6, -0.195, -0.792, 0.271, 6.06, -0.711, 0.68, -0.184, 0.657},
      {0.553, 0.0982, -0.652, 0.285, -0.119, 0.493, -0.122, -0.0911, 0.396}}},
    {"sensor_gain",
     2,
     {{0.181, -0.199, 0.0224, 0.316, 0.155, -0.121, 0.403, -0.184, 0.371},
      {-119, 0.0529, -1.25, 0.425, 2.41, -0.908, -0.121, 0.334, 1.57}}},
    {"sensor_offset",
     1,
     {{0.22, 173, 0.123, 0.41, -1.53, -0.247, 0.368, -0.184, 0.377},
      {0.524, 0.171, -0.521, 0.312, -0.118, 0.491, -0.146, 0.334, 1.13}}},
    {"sensor_offset",
     2,
     {{0.181, -0.252, 0.0224, 0.316, 0.155, -0.121, 0.403, -0.184, 0.371},
      {0.522, 138, -0.519, 0.307, -0.0847, 0.484, -0.152, 0.334, 1.13}}},
    {"sensor_noise",
     1,
     {{0.832, 1.5, -1.7, -5.46, -2.66, -6.36, 48.8, 5.49, 68.2},
      {0.542, -1.27, -0.666, 0.273, -0.0914, 0.51, -0.13, 0.334, 0.258}}},
    {"sensor_noise",
     2,
     {{0.181, 1.4, 0.0224, 0.316, 0.155, -0.121, 0.403, -0.184, 0.371},
      {4.34, -6.26, -7.08, 4.11, -4.33, 1.09, 32.5, 2.76, 49.3}}},
    {"tendon_slack",
     1,
     {{0.248, -0.333, -0.0108, 0.39, 0.162, -0.207, 0.4, -0.184, 48.4},
      {0.55, 0.214, -0.669, 0.278, -0.154, 0.501, -0.118, 0.334, 0.283}}},
    {"tendon_slack",
     2,
     {{0.181, -0.242, 0.0224, 0.316, 0.155, -0.121, 0.403, -0.184, 0.371},
      {0.552, 0.139, -0.661, 0.282, -0.147, 0.509, -0.119, 0.334, 146}}},
    {"tendon_stiffness",
     1,
     {{0.881, 5.44, -6.29, -3.26, 4.32, 23.4, 0.282, -0.848, -6.5},
      {0.546, -4.36, -0.665, 0.279, -0.117, 0.499, -0.12, -0.0911, 0.295}}},
    {"tendon_stiffness",
     2,
     {{0.181, -1.01, 0.0224, 0.316, 0.155, -0.121, 0.403, -0.184, 0.371},
      {1.63, 3.95, -1.93, -5.41, -1.49, 9.23, 5.02, 5.13, -6.04}}},
    {"tendon_friction",
     1,
     {{0.283, -0.142, -0.294, 0.135, 137, 12.8, 0.917, -0.184, 0.827},
      {0.591, 0.0728, -0.788, 0.228, -0.174, 0.548, -0.104, 0.334, -0.39}}},
    {"tendon_friction",
     2,
     {{0.181, -0.414, 0.0224, 0.316, 0.155, -0.121, 0.403, -0.184, 0.371},
      {0.412, 0.882, -0.36, -1.17, 257, 23.1, 3.15, -0.273, 4.63}}},
    {"motor_torque",
     1,
     {{0.0296, 249, 1.07e+04, 89.8, 154, 8.63, 2.99, -0.184, 3.88},
      {0.538, -197, -0.602, 0.288, -0.174, 0.485, -0.135, -0.0911, 0.615}}},
    {"motor_torque",
     2,
     {{0.181, -268, 0.0224, 0.316, 0.155, -0.121, 0.403, -0.184, 0.371},
      {0.795, 213, 5.28e+03, 43.4, 301, 15.8, 4.35, 0.334, 2.75}}},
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
