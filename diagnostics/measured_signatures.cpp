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
     {{-80.6, 0.142, -0.939, -0.103, 5.84, 0.225, 0.173, -0.339, 0},
      {0.209, 0.121, -0.0642, -0.322, -0.119, -0.128, -0.216, 0, 0}}},
    {"sensor_gain",
     2,
     {{0.178, 0.196, -0.467, -0.0515, -0.629, 0.646, 0.0689, -0.339, 0},
      {-148, -0.0227, -0.68, 0.0771, 1.35, -2.15, -0.279, 0.214, 0}}},
    {"sensor_offset",
     1,
     {{0.186, 141, -0.399, -0.00996, -2.43, 0.682, 0.0306, -0.339, 0},
      {0.161, 0.101, 0.218, -0.254, -0.0997, -0.247, -0.24, 0, 0}}},
    {"sensor_offset",
     2,
     {{0.178, 0.117, -0.467, -0.0515, -0.629, 0.646, 0.0689, -0.339, 0},
      {0.167, 101, 0.214, -0.251, -0.11, -0.257, -0.239, 0, 0}}},
    {"sensor_noise",
     1,
     {{-0.655, -1.88, 0.0119, -7.09, -4.29, -1.79, 34.7, -13.9, 0},
      {0.214, 1.68, -0.0383, -0.325, -0.12, -0.18, -0.194, 0, 0}}},
    {"sensor_noise",
     2,
     {{0.178, 2.13, -0.467, -0.0515, -0.629, 0.646, 0.0689, -0.339, 0},
      {1.72, -7.84, -3.29, 12.8, -2.38, -3.82, 23.2, -2.57, 0}}},
    {"tendon_slack",
     1,
     {{0.0773, 0.346, -0.29, 0.124, -0.612, 0.813, 0.147, -0.339, 0},
      {0.23, -0.0102, -0.0603, -0.329, -0.0804, -0.148, -0.21, 0, 0}}},
    {"tendon_slack",
     2,
     {{0.178, 0.282, -0.467, -0.0515, -0.629, 0.646, 0.0689, -0.339, 0},
      {0.337, -0.4, -0.582, 0.681, -0.0766, -1.92, -1.44, 0, 0}}},
    {"tendon_stiffness",
     1,
     {{4.02, 1.98, -6.41, -2.5, 3.9, 19.3, 4.02, -0.677, 0},
      {0.223, -1.32, -0.0583, -0.332, -0.0898, -0.131, -0.227, 0.214, 0}}},
    {"tendon_stiffness",
     2,
     {{0.178, -0.622, -0.467, -0.0515, -0.629, 0.646, 0.0689, -0.339, 0},
      {0.321, 3.34, 0.133, -11.1, -0.863, 14.1, 5.26, 1.28, 0}}},
    {"tendon_friction",
     1,
     {{0.323, 0.429, -1.03, -0.305, 151, 7.55, 0.321, -0.339, 0},
      {0.247, -0.102, -0.16, -0.359, -0.155, -0.176, -0.18, 0.214, 0}}},
    {"tendon_friction",
     2,
     {{0.178, 0.0104, -0.467, -0.0515, -0.629, 0.646, 0.0689, -0.339, 0},
      {0.579, 0.728, -0.397, -3.07, 140, 31.6, 5.26, -0.214, 0}}},
    {"motor_torque",
     1,
     {{0.482, 202, 7.18e+03, 75.9, 169, 5.04, 1.79, -0.677, 0},
      {0.255, -145, -0.142, -0.355, -0.129, -0.124, -0.198, 0.214, 0}}},
    {"motor_torque",
     2,
     {{0.178, -217, -0.467, -0.0515, -0.629, 0.646, 0.0689, -0.339, 0},
      {0.481, 157, 5.91e+03, 67.5, 163, 20.6, 7.84, -1.5, 0}}},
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
