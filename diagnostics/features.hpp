#pragma once
// The per-joint quantities the drift monitor watches, taken from one calibration result.

#include <array>
#include <cstddef>
#include <string_view>

#include "estimator/calibration_result.hpp"

namespace gravitas::diagnostics {

enum class Feature : std::uint8_t {
  kGain,           ///< gain_deg_per_v
  kOffset,         ///< offset_deg
  kGravityMoment,  ///< gravity_moment_n_m
  kInertia,        ///< inertia_kg_m2
  /// friction_at_sweep_n_m: coulomb_friction_n_m + viscous_friction_n_m_s_per_rad times the
  /// model's friction speed (below). A gain phase sweeps each joint at one speed, so the fit
  /// tells the two friction terms apart only through the corners: their errors are almost
  /// perfectly anti-correlated (two-link, 40 units: -1.000 and -0.998) while their sum at that
  /// speed is known 5-15 times better than either.
  kCoulomb,
  kViscous,             ///< viscous_friction_n_m_s_per_rad
  kLogResidual,         ///< ln(torque_residual_rms_n_m): noise multiplies it, so watch its log
  kConvergenceTime,     ///< converged_after_s
  kReversalDistortion,  ///< ln(reversal_distortion): the backlash probe, a ratio, so its log
};

inline constexpr std::size_t kFeatureCount = 9;

[[nodiscard]] std::string_view to_string(Feature feature);

/// Values of every feature (NaN where the result lacks it) and the standard deviation the
/// estimator itself reports for it (from its 95 % interval; NaN where it reports none).
struct FeatureVector {
  std::array<double, kFeatureCount> value{};
  std::array<double, kFeatureCount> reported_sigma{};
};

/// The friction feature's value: coulomb + speed * viscous, or the Coulomb level alone at speed 0
/// (where the viscous term may be missing).
[[nodiscard]] double friction_at_speed(double coulomb_n_m, double viscous_n_m_s_per_rad,
                                       double speed_rad_per_s);

/// friction_speed_rad_per_s: the speed at which the joint's friction terms are best determined
/// together (MeasuredModel::friction_speed_rad_per_s; 0 where none is known, which makes the
/// friction feature the Coulomb level alone).
[[nodiscard]] FeatureVector extract_features(const estimator::JointResult& joint,
                                             double friction_speed_rad_per_s = 0.0);

}  // namespace gravitas::diagnostics
