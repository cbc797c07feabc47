#pragma once
// The per-joint quantities the drift monitor watches, taken from one calibration result.

#include <array>
#include <cstddef>
#include <string_view>

#include "estimator/calibration_result.hpp"

namespace gravitas::diagnostics {

enum class Feature : std::uint8_t {
  kGain,                ///< gain_deg_per_v
  kOffset,              ///< offset_deg
  kGravityMoment,       ///< gravity_moment_n_m
  kInertia,             ///< inertia_kg_m2
  kCoulomb,             ///< coulomb_friction_n_m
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

[[nodiscard]] FeatureVector extract_features(const estimator::JointResult& joint);

}  // namespace gravitas::diagnostics
