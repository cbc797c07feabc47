#pragma once
// Seeded synthetic calibration results for the diagnostics tests: a healthy two-joint stream
// with plausible spreads (the scales of the two-link model's estimates).

#include <cmath>
#include <random>

#include "estimator/calibration_result.hpp"

namespace gravitas::diagnostics::synthetic {

inline estimator::JointResult healthy_joint(int joint, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  estimator::JointResult j;
  j.joint = joint;
  j.status = estimator::JointStatus::kConverged;
  j.gain_deg_per_v = -7.6 + 0.004 * n(rng);
  j.offset_deg = 10.0 + 0.01 * n(rng);
  j.gain_ci95_deg_per_v = {j.gain_deg_per_v - 0.004, j.gain_deg_per_v + 0.004};
  j.offset_ci95_deg = {j.offset_deg - 0.01, j.offset_deg + 0.01};
  j.gravity_moment_n_m = 0.6 + 0.002 * n(rng);
  j.inertia_kg_m2 = 0.015 + 0.0002 * n(rng);
  j.coulomb_friction_n_m = 0.05 + 0.001 * n(rng);
  j.viscous_friction_n_m_s_per_rad = 0.004 + 0.0002 * n(rng);
  j.torque_residual_rms_n_m = 0.01 * std::exp(0.03 * n(rng));
  j.converged_after_s = 8.0 + 0.5 * n(rng);
  j.max_current_fraction = 0.4;
  return j;
}

inline estimator::CalibrationResult cycle(std::mt19937_64& rng, int joints = 2) {
  estimator::CalibrationResult r;
  r.device = "test";
  for (int j = 1; j <= joints; ++j) r.joints.push_back(healthy_joint(j, rng));
  return r;
}

}  // namespace gravitas::diagnostics::synthetic
