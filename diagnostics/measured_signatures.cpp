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
// (estimator with the warm-up gain phase, the antagonism test and the backlash probe,
// 2026-12-16).
// Each row: kind, faulty joint, then per joint the standardised shift of every feature
// (gain_deg_per_v, offset_deg, gravity_moment_n_m, inertia_kg_m2, coulomb_friction_n_m,
// viscous_friction_n_m_s_per_rad, log_torque_residual, converged_after_s, log_reversal_distortion).
// Re-measure after any change to the estimator or the plant, and paste the output here.
constexpr Row kTwoLink[] = {
    {"sensor_gain",
     1,
     {{-150, 0.022, -0.768, -0.0921, 5.84, -0.478, 0.0337, 0, 0.172},
      {0.0805, 0.146, -0.0758, -0.169, 0.559, -0.115, 0.42, 0, 0.176}}},
    {"sensor_gain",
     2,
     {{0.0745, 0.0808, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, -0.084},
      {-144, 0.035, -0.784, 0.0467, 1.72, -0.95, 0.505, 0, 1.4}}},
    {"sensor_offset",
     1,
     {{0.0847, 199, 0.196, -0.00229, -2.43, -0.0163, -0.133, 0, -0.0756},
      {0.0447, 0.139, 0.0973, -0.14, 0.598, -0.116, 0.4, -0.0589, 0.928}}},
    {"sensor_offset",
     2,
     {{0.0745, 0.0117, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, -0.084},
      {0.0427, 98.9, 0.104, -0.14, 0.588, -0.117, 0.408, -0.0589, 0.918}}},
    {"sensor_noise",
     1,
     {{1.96, 2.72, -3.08, -6.9, -4.29, -2.51, 38.9, 0, 56.1},
      {-0.036, -1.18, -0.0298, -0.105, 0.574, 0.00698, 0.478, 0, 0.0417}}},
    {"sensor_noise",
     2,
     {{0.0745, 1.56, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, -0.084},
      {4.33, -3.68, -7.47, 2.65, 0.141, -0.832, 23.7, 0.884, 51.6}}},
    {"tendon_slack",
     1,
     {{0.0506, 0.0115, 0.114, -0.0821, -0.612, -0.0675, -0.156, 0, 40.1},
      {0.0768, 0.149, -0.085, -0.175, 0.587, -0.118, 0.417, 0, 0.0727}}},
    {"tendon_slack",
     2,
     {{0.0745, 0.0326, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, -0.084},
      {-0.0289, 0.0981, -0.0329, -0.095, 0.587, 0.00748, 0.483, 0, 150}}},
    {"tendon_stiffness",
     1,
     {{0.153, 7.24, -6.17, -3.65, 3.9, 15.1, 0.044, 0, -5.24},
      {0.0802, -3.45, -0.0854, -0.174, 0.574, -0.114, 0.403, 0, 0.0841}}},
    {"tendon_stiffness",
     2,
     {{0.0745, -0.842, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, -0.084},
      {1.37, 2.83, -1.71, -5.01, 0.0218, 5.91, 4, 3.77, -7.96}}},
    {"tendon_friction",
     1,
     {{0.329, -0.0189, -0.223, -0.217, 151, 7.86, 0.278, 0, 0.256},
      {-0.034, 0.121, -0.156, -0.128, 0.544, 0.024, 0.499, 0, -0.627}}},
    {"tendon_friction",
     2,
     {{0.0745, -0.171, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, -0.084},
      {-0.161, 0.649, 0.403, -1.49, 111, 15.1, 2.63, -0.0589, 4.52}}},
    {"motor_torque",
     1,
     {{0.143, 285, 1.13e+04, 86.8, 169, 4.93, 1.91, 0, 2.79},
      {0.0557, -142, 0.000329, -0.164, 0.611, -0.116, 0.401, 0, 0.433}}},
    {"motor_torque",
     2,
     {{0.0745, -307, 0.0943, -0.0914, -0.629, -0.044, -0.138, 0, -0.084},
      {0.296, 153, 7.07e+03, 37.3, 129, 10, 3.46, 0.0589, 2.61}}},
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
