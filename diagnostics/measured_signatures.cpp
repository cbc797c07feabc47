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
// (estimator with the warm-up gain phase and the antagonism test, 2026-12-16).
// Each row: kind, faulty joint, then per joint the standardised shift of every feature
// (gain_deg_per_v, offset_deg, gravity_moment_n_m, inertia_kg_m2, coulomb_friction_n_m,
// viscous_friction_n_m_s_per_rad, log_torque_residual, converged_after_s, backlash_deg). Re-measure
// after any change to the estimator or the plant, and paste the output here.
constexpr Row kTwoLink[] = {
    {"sensor_gain",
     1,
     {{-150, 0.22, -0.768, -0.0921, 5.84, -0.478, 0.0337, 0, 0},
      {-0.111, -0.571, -0.17, 0.554, 0.445, -0.0651, 0.166, -0.289, 0}}},
    {"sensor_gain",
     2,
     {{0.0745, 0.272, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, 0},
      {-92.6, -0.689, -0.64, 0.765, 1.75, -1.3, 0.15, -0.289, 0}}},
    {"sensor_offset",
     1,
     {{0.0847, 206, 0.196, -0.00229, -2.43, -0.0163, -0.133, 0, 0},
      {-0.138, -0.592, -0.0566, 0.59, 0.473, -0.0903, 0.155, -0.289, 0}}},
    {"sensor_offset",
     2,
     {{0.0745, 0.213, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, 0},
      {-0.135, 144, -0.0587, 0.592, 0.514, -0.101, 0.152, -0.289, 0}}},
    {"sensor_noise",
     1,
     {{1.96, 3.01, -3.08, -6.9, -4.29, -2.51, 38.9, 0, 0},
      {-0.107, -2.49, -0.163, 0.55, 0.461, -0.0696, 0.165, -0.289, 0}}},
    {"sensor_noise",
     2,
     {{0.0745, 2.35, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, 0},
      {1.12, -8.56, -4.14, 5.85, -1.11, -1.55, 22.4, -0.0962, 0}}},
    {"tendon_slack",
     1,
     {{0.0506, 0.207, 0.114, -0.0821, -0.612, -0.0675, -0.156, 0, 0},
      {-0.111, -0.557, -0.167, 0.548, 0.496, -0.0671, 0.171, -0.289, 0}}},
    {"tendon_slack",
     2,
     {{0.0745, 0.212, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, 0},
      {-0.1, -0.552, -0.174, 0.536, 0.493, -0.0647, 0.167, -0.289, 0}}},
    {"tendon_stiffness",
     1,
     {{0.153, 7.69, -6.17, -3.65, 3.9, 15.1, 0.044, 0, 0},
      {-0.12, -5.82, -0.156, 0.554, 0.474, -0.0682, 0.163, -0.289, 0}}},
    {"tendon_stiffness",
     2,
     {{0.0745, -0.674, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, 0},
      {0.813, 3.39, -1.34, -6.64, -0.173, 7.54, 3.65, 9.91, 0}}},
    {"tendon_friction",
     1,
     {{0.329, 0.159, -0.223, -0.217, 151, 7.86, 0.278, 0, 0},
      {-0.11, -0.534, -0.202, 0.555, 0.497, -0.0638, 0.166, -0.289, 0}}},
    {"tendon_friction",
     2,
     {{0.0745, 0.0265, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, 0},
      {-0.222, 0.151, 0.0807, -1.21, 123, 19.7, 2.28, -1.64, 0}}},
    {"motor_torque",
     1,
     {{-0.0786, 295, 1.13e+04, 87.4, 169, 6.07, 3.66, 0, 0},
      {-0.313, -208, -0.0611, 0.536, 0.996, -0.327, -0.439, -0.289, 0}}},
    {"motor_torque",
     2,
     {{0.0745, -317, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, 0},
      {0.252, 223, 4.46e+03, 54.5, 144, 13.1, 3.06, -0.289, 0}}},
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
