#include "diagnostics/features.hpp"

#include <cmath>

namespace gravitas::diagnostics {
namespace {

constexpr std::array<std::string_view, kFeatureCount> kNames{
    "gain_deg_per_v",         "offset_deg",
    "gravity_moment_n_m",     "inertia_kg_m2",
    "friction_at_sweep_n_m",  "viscous_friction_n_m_s_per_rad",
    "log_torque_residual",    "converged_after_s",
    "log_reversal_distortion"};

double sigma_from_ci95(const estimator::Interval& ci) {
  const double width = ci[1] - ci[0];
  return std::isfinite(width) && width >= 0.0 ? width / (2.0 * 1.959964) : estimator::kNotAvailable;
}

/// ln(value) for the ratio-like features, NaN where the value is missing or not positive.
double log_or_missing(double value) {
  return value > 0.0 ? std::log(value) : estimator::kNotAvailable;
}

}  // namespace

std::string_view to_string(Feature feature) { return kNames[static_cast<std::size_t>(feature)]; }

double friction_at_speed(double coulomb_n_m, double viscous_n_m_s_per_rad, double speed_rad_per_s) {
  return speed_rad_per_s == 0.0 ? coulomb_n_m
                                : coulomb_n_m + speed_rad_per_s * viscous_n_m_s_per_rad;
}

FeatureVector extract_features(const estimator::JointResult& joint,
                               double friction_speed_rad_per_s) {
  FeatureVector f;
  f.value.fill(estimator::kNotAvailable);
  f.reported_sigma.fill(estimator::kNotAvailable);
  const auto set = [&](Feature k, double v) { f.value[static_cast<std::size_t>(k)] = v; };
  set(Feature::kGain, joint.gain_deg_per_v);
  set(Feature::kOffset, joint.offset_deg);
  set(Feature::kGravityMoment, joint.gravity_moment_n_m);
  set(Feature::kInertia, joint.inertia_kg_m2);
  set(Feature::kCoulomb,
      friction_at_speed(joint.coulomb_friction_n_m, joint.viscous_friction_n_m_s_per_rad,
                        friction_speed_rad_per_s));
  set(Feature::kViscous, joint.viscous_friction_n_m_s_per_rad);
  set(Feature::kLogResidual, log_or_missing(joint.torque_residual_rms_n_m));
  set(Feature::kConvergenceTime, joint.converged_after_s);
  set(Feature::kReversalDistortion, log_or_missing(joint.reversal_distortion));
  f.reported_sigma[static_cast<std::size_t>(Feature::kGain)] =
      sigma_from_ci95(joint.gain_ci95_deg_per_v);
  f.reported_sigma[static_cast<std::size_t>(Feature::kOffset)] =
      sigma_from_ci95(joint.offset_ci95_deg);
  return f;
}

}  // namespace gravitas::diagnostics
