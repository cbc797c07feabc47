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
// Each row: kind, faulty joint, then per joint the standardised shift of every feature
// (gain_deg_per_v, offset_deg, gravity_moment_n_m, inertia_kg_m2, coulomb_friction_n_m,
// viscous_friction_n_m_s_per_rad, log_torque_residual, converged_after_s, backlash_deg). Re-measure
// after any change to the estimator or the plant, and paste the output here.
constexpr Row kTwoLink[] = {
    {"sensor_gain",
     1,
     {{-94.6, 0.0183, -0.537, 0.625, 19.9, -2.24, -0.183, -0.162, 0},
      {-0.191, 0.0899, 0.0618, -0.203, 0.295, -0.145, -0.179, -0.0953, 0}}},
    {"sensor_gain",
     2,
     {{0.311, 0.0101, -0.425, 0.169, -0.572, 0.0845, -0.117, -0.162, 0},
      {-45.6, 0.0387, -0.376, -0.535, 1.73, -6.85, -0.158, 0.572, 0}}},
    {"sensor_offset",
     1,
     {{0.485, 98.3, -0.371, 0.561, -0.564, -0.0325, -0.134, -0.162, 0},
      {-0.0514, 0.302, 0.3, -0.458, 0.293, -0.216, -0.181, -0.0953, 0}}},
    {"sensor_offset",
     2,
     {{0.311, -0.225, -0.425, 0.169, -0.572, 0.0845, -0.117, -0.162, 0},
      {-0.0509, 47.8, 0.303, -0.463, 0.295, -0.209, -0.179, -0.0953, 0}}},
    {"sensor_noise",
     1,
     {{5.06, -11.7, 2.84, 6.35, -4.83, 9.22, -5.43, -67.2, 0},
      {-0.155, 5.73, 0.0638, -0.248, 0.293, -0.178, -0.127, -0.0953, 0}}},
    {"sensor_noise",
     2,
     {{0.311, 2.52, -0.425, 0.169, -0.572, 0.0845, -0.117, -0.162, 0},
      {0.924, -7.38, 0.94, -4.48, -1.09, 0.212, 0.727, -3.24, 0}}},
    {"tendon_slack",
     1,
     {{76.8, -39.4, -26.4, -32.1, -0.566, 3.97, 41.2, -32.2, 0},
      {-0.159, 18.1, 0.0729, -0.249, 0.26, -0.177, -0.142, 0, 0}}},
    {"tendon_slack",
     2,
     {{0.311, 14.4, -0.425, 0.169, -0.572, 0.0845, -0.117, -0.162, 0},
      {56.8, -33.3, -33.3, 3.94, 0.289, 45.9, 12.8, -0.381, 0}}},
    {"tendon_stiffness",
     1,
     {{16.1, -22.2, 0.2, -56.3, 8.69, 11.2, 35.8, -66.5, 0},
      {-0.17, 10.6, 0.0825, -0.242, 0.28, -0.154, -0.169, -0.0953, 0}}},
    {"tendon_stiffness",
     2,
     {{0.311, 0.0845, -0.425, 0.169, -0.572, 0.0845, -0.117, -0.162, 0},
      {-30.1, -4.49, 18.4, -5.72, 2.09, 19.3, 8.95, -5.62, 0}}},
    {"tendon_friction",
     1,
     {{3.56, 0.0584, -4.03, -3.35, 206, 31.3, 5.66, -0.809, 0},
      {-0.186, -0.0286, -0.0275, -0.16, 0.291, -0.165, -0.107, -0.0953, 0}}},
    {"tendon_friction",
     2,
     {{0.311, -0.311, -0.425, 0.169, -0.572, 0.0845, -0.117, -0.162, 0},
      {0.429, 1.01, -0.625, -1.67, 142, 67.2, 2.98, -0.762, 0}}},
    {"motor_torque",
     1,
     {{13.9, 137, 4.51e+03, 189, 275, 29.8, 3.21, 5.99, 0},
      {-0.225, -65.9, 0.023, -0.15, 0.266, -0.0873, -0.196, -0.0953, 0}}},
    {"motor_torque",
     2,
     {{0.311, -152, -0.425, 0.169, -0.572, 0.0845, -0.117, -0.162, 0},
      {-0.00629, 73.9, 1.54e+03, 62.4, 172, 66.7, 6.5, -1.91, 0}}},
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
