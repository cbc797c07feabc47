#pragma once
// Measures what diagnostics/measured_models.hpp ships with a device model, on the simulated
// plant: the cycle-to-cycle spread of every (joint, feature) of a healthy unit (the detectors'
// prior scale) and the fault signatures (how each fault kind on each joint moves every joint's
// features, in units of that spread). Units differ (plant/unit_variation.hpp): the spread is the
// pooled within-unit standard deviation, and a signature is the mean of fault-minus-healthy
// differences on the same unit and noise seed, so unit-to-unit differences cancel from both.

#include <cstdint>
#include <string>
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
  std::vector<diagnostics::Signature> signatures;
  std::vector<double> magnitudes;  ///< the fault magnitude of each signature
};

[[nodiscard]] MeasuredTables measure_signatures(const SignatureMeasurement& settings);

/// The whole source file diagnostics/measured_<model>.cpp, defining `symbol`.
[[nodiscard]] std::string tables_as_cpp(const MeasuredTables& tables, const std::string& symbol,
                                        const std::string& command);

/// A human summary: spreads and unit-to-unit ratios per joint and feature.
[[nodiscard]] std::string tables_summary(const MeasuredTables& tables);

}  // namespace gravitas::daemon::harness
