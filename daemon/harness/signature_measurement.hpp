#pragma once
// Measures what diagnostics/measured_models.hpp ships with a device model, on the simulated
// plant: the cycle-to-cycle spread of every (joint, feature) of a healthy unit (the detectors'
// prior scale) and the fault signatures (how each fault kind on each joint moves every joint's
// features, in units of that spread). Units differ (plant/unit_variation.hpp): the spread is the
// pooled within-unit standard deviation, and a signature is the mean of fault-minus-healthy
// differences on the same unit and noise seed, so unit-to-unit differences cancel from both.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "diagnostics/features.hpp"
#include "diagnostics/signatures.hpp"
#include "estimator/calibration.hpp"

namespace gravitas::daemon::harness {

struct SignatureMeasurement {
  std::string device = "two-link";
  int units = 20;            ///< healthy units drawn from the model's tolerances
  int cycles_per_unit = 10;  ///< healthy cycles of each, with their own noise seeds
  int fault_units = 6;       ///< the first units, each given every fault at these multiples
  std::vector<double> multiples{1.0, 2.5};  ///< of the documented minimum (fractions lost <= 0.9)
  std::uint64_t seed = 1000000;  ///< unit u is seeded seed + u (apart from the scenario seeds)
  int jobs = 1;
  estimator::CalibrationOptions calibration;
};

struct MeasuredTables {
  std::string device;
  int joint_count = 0;
  int spread_dof = 0;  ///< units x (cycles per unit - 1)
  /// spread[j][f]: pooled within-unit standard deviation (0 where not available)
  std::vector<std::array<double, diagnostics::kFeatureCount>> spread;
  /// between-unit standard deviation of the unit means over spread (how much units differ)
  std::vector<std::array<double, diagnostics::kFeatureCount>> unit_ratio;
  /// scale_dof[j][f]: degrees of freedom of a unit's own spread about spread[j][f] (infinite
  /// where the units' sample variances scatter no more than sampling alone makes them)
  std::vector<std::array<double, diagnostics::kFeatureCount>> scale_dof;
  std::vector<diagnostics::Signature> signatures;
  std::vector<double> magnitudes;  ///< the fault magnitude of each signature
  /// Per joint, rad/s: the friction feature's speed (MeasuredModel::friction_speed_rad_per_s).
  std::vector<double> friction_speed_rad_per_s;
};

/// The speed w (rad/s) minimising the pooled within-group variance of c + w v over groups of
/// (coulomb c, viscous v) pairs, -cov(c, v) / var(v) within groups; 0 when v does not vary.
[[nodiscard]] double friction_speed(
    const std::vector<std::vector<std::pair<double, double>>>& groups);

[[nodiscard]] MeasuredTables measure_signatures(const SignatureMeasurement& settings);

/// Degrees of freedom nu of the units' own variances about the pooled one, from each unit's
/// (sample variance, its degrees of freedom m - 1). A unit's sample variance is
/// sigma_u^2 chi2_{m-1} / (m - 1), so log s^2 scatters by trigamma((m - 1) / 2) from sampling
/// alone; what scatters beyond that is log sigma_u^2, whose variance for a scaled-inverse-
/// chi-squared with nu degrees of freedom is trigamma(nu / 2). Infinite when the excess is not
/// positive (units do not differ measurably) or fewer than 3 units have a variance.
[[nodiscard]] double unit_scale_dof(const std::vector<std::pair<double, double>>& variance_and_dof);

/// The whole source file diagnostics/measured_<model>.cpp, defining `symbol`.
[[nodiscard]] std::string tables_as_cpp(const MeasuredTables& tables, const std::string& symbol,
                                        const std::string& command);

/// A human summary: spreads and unit-to-unit ratios per joint and feature.
[[nodiscard]] std::string tables_summary(const MeasuredTables& tables);

}  // namespace gravitas::daemon::harness
