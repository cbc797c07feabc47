#pragma once
// The 95 % intervals of gain and offset: the run's own standard error pooled with its device
// model's measured error scale.
//
// Why: a calibration's own error estimate has few degrees of freedom (the gain's comes from three
// 2 s blocks, 2 dof; Student's t is then 4.30) and misreads part of its model error as noise or
// misses it (a unit's torque constants off their nominal, which the gravity fit cannot see). An
// interval from it alone was 3-7 times the RMS error on two-link and too narrow on six-dof's
// wrist. The error scale of each parameter is a property of the model, its tolerances and the
// procedure, measured offline over many manufactured units like the diagnostics' spreads
// (tests/bench/interval_prior_table.py writes measured_interval_prior.cpp). It enters as the
// conjugate prior of the error variance, the same posterior the change detector uses
// (diagnostics/change_detector.hpp):
//
//   s^2  = (nu0 * sigma0^2 + nu * (c * se)^2) / (nu0 + nu)
//   half = t_0.975(nu0 + nu) * s
//
// with se the run's standard error and nu its degrees of freedom, sigma0 the parameter's RMS
// error over the measured units, c = sigma0 / RMS(se) over the same units (the run's estimate
// put on the scale of the error it misses or over-reads), nu0 the prior's weight in degrees of
// freedom. A unit much noisier than the model's gets a wider interval, pulled towards the
// model's scale by nu0 / (nu0 + nu).
//
// Priors carry spreads only, never a unit's values.

#include <span>
#include <string_view>

namespace gravitas::estimator {

struct ParameterPrior {
  /// RMS error of the parameter over the measured units: the gain's as a fraction of |gain|,
  /// the offset's in degrees. 0: not measured (the run's own interval applies).
  double error_sd = 0.0;
  /// sigma0 over the RMS of the run's standard error over the same units (dimensionless, > 0).
  double se_scale = 1.0;
};

struct JointIntervalPrior {
  ParameterPrior gain;
  ParameterPrior offset;
};

struct MeasuredIntervalPrior {
  std::string_view device;  ///< device model name (DeviceDescription::name)
  int joint_count;
  int units;                                   ///< manufactured units it was measured over
  int prior_dof;                               ///< nu0
  std::string_view command;                    ///< the command that measured it
  std::span<const JointIntervalPrior> joints;  ///< per joint (index joint - 1)
};

/// The measured prior of `device` with `joint_count` joints, or nullptr when none was measured.
[[nodiscard]] const MeasuredIntervalPrior* measured_interval_prior(std::string_view device,
                                                                   int joint_count);

/// Half-width of the pooled 95 % interval (the equations above), in the unit of `se`; `sigma0`
/// is prior.error_sd in that unit.
/// Preconditions: se >= 0 finite, dof >= 1, prior_dof >= 1, sigma0 > 0, se_scale > 0.
[[nodiscard]] double pooled_half_width(double se, int dof, double sigma0, double se_scale,
                                       int prior_dof);

}  // namespace gravitas::estimator
