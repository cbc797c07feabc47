#pragma once
// What is measured offline on a device model and shipped with it: the cycle-to-cycle spread of
// every (joint, feature) of a healthy unit, which the change detectors take as their prior scale,
// and the fault signatures isolation compares with. Both come from one run of
// `gravitas-harness signatures --device D --output diagnostics/measured_<model>.cpp`, which
// writes the table's source file whole, with the command in its header.

#include <cstddef>
#include <span>
#include <string_view>

#include "diagnostics/features.hpp"
#include "plant/fault.hpp"

namespace gravitas::diagnostics {

/// One measured signature: the standardised shift of every (joint, feature) when `kind` strikes
/// `joint`, row-major (joint_count rows of kFeatureCount values).
struct SignatureRow {
  plant::FaultKind kind;
  int joint;  ///< 1-based faulty joint
  const double* shift;
};

struct MeasuredModel {
  std::string_view device;  ///< device model name (DeviceDescription::name)
  int joint_count;
  /// Degrees of freedom of each pooled spread: units x (cycles per unit - 1).
  int spread_dof;
  std::string_view command;  ///< the command that measured it
  /// Pooled within-unit standard deviation between cycles, in each feature's unit, row-major
  /// (joint_count x kFeatureCount); 0 where the feature is not available (no scale).
  std::span<const double> spread;
  std::span<const SignatureRow> signatures;
  /// Degrees of freedom of a unit's own spread about `spread`, same layout: units differ in how
  /// noisy their estimates are, and a unit's variance is taken as scaled-inverse-chi-squared
  /// about the pooled one with this many degrees of freedom (infinite: units do not differ
  /// measurably). Estimated from the scatter of the units' log sample variances beyond what
  /// sampling alone gives (harness signature_measurement.cpp).
  std::span<const double> scale_dof = {};
  /// Per joint, rad/s: the speed w at which coulomb + w * viscous varies least between a
  /// healthy unit's cycles (pooled within-unit -cov(c, v) / var(v)), the friction feature's
  /// weight (features.hpp). Empty: 0 for every joint.
  std::span<const double> friction_speed_rad_per_s = {};
};

/// The factor that turns a pooled spread measured with `dof` degrees of freedom into its
/// one-sided 95 % upper confidence bound, sqrt(dof / chi2_0.05(dof)) (Wilson-Hilferty's
/// approximation of the quantile): a scale measured on finitely many cycles must not be taken
/// smaller than it may be, or every false-alarm rate grows (1.07 at 360 dof, 1.18 at 60).
[[nodiscard]] double spread_upper_bound_factor(int dof);

/// The measured tables of `device` with `joint_count` joints, or nullptr when none were measured.
[[nodiscard]] const MeasuredModel* measured_model(std::string_view device, int joint_count);

}  // namespace gravitas::diagnostics
