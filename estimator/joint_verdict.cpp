#include "estimator/joint_verdict.hpp"

#include <algorithm>
#include <cmath>

namespace gravitas::estimator {

Verdict decide_verdict(const VerdictEvidence& e, const CalibrationOptions& o) {
  const double samples = static_cast<double>(std::max(1L, e.samples));
  const double bad_fraction = static_cast<double>(e.bad_samples) / samples;
  const double sat_fraction = static_cast<double>(e.current_saturated_samples) / samples;
  if (!e.hardware_refusal.empty()) {
    return {JointStatus::kNotConverged, FailureCause::kHardwareRefused, e.hardware_refusal};
  }
  if (e.stuck) {
    return {JointStatus::kNotConverged, e.stuck_cause, e.stuck_reason};
  }
  if (!e.tendon_failure.empty()) {
    return {JointStatus::kNotConverged, FailureCause::kTendonAntagonism, e.tendon_failure};
  }
  if (bad_fraction > o.self_test.max_bad_sample_fraction) {
    return {JointStatus::kSaturated, FailureCause::kInvalidSamples,
            std::to_string(100.0 * bad_fraction) +
                " % of the sensor samples were invalid or saturated"};
  }
  if (sat_fraction > o.self_test.max_current_saturation_fraction) {
    return {JointStatus::kSaturated, FailureCause::kCurrentSaturated,
            "the motors were at their current limit for " + std::to_string(100.0 * sat_fraction) +
                " % of the samples"};
  }
  if (!e.gain_phase_ok) {
    return {e.gain_phase_failure_status, e.gain_phase_failure_cause, e.gain_phase_failure};
  }
  if (std::isfinite(e.gravity_moment_n_m) &&
      e.gravity_moment_n_m < o.self_test.min_gravity_fraction * e.max_torque_n_m) {
    return {JointStatus::kUnobservable, FailureCause::kGravityTooSmall,
            "the measured gravity torque amplitude is too small to excite the joint"};
  }
  if (!e.gain_settled) {
    return {JointStatus::kNotConverged, FailureCause::kNotSettled,
            "the adaptive estimates were still changing at the end of the gain phase (" +
                std::to_string(e.gain_attempts) + " attempt" + (e.gain_attempts > 1 ? "s" : "") +
                ")"};
  }
  if (!e.offset_fit_ok) {
    return {JointStatus::kNotConverged, FailureCause::kOffsetFitFailed,
            "offset fit failed: " + e.offset_fit_reason};
  }
  if (!e.offset_identifiable) {
    return {JointStatus::kUnobservable, FailureCause::kOffsetNotIdentifiable,
            "the offset cannot be separated from the centre of mass direction"};
  }
  if (o.batch.refine &&
      std::abs(e.gain_sd_deg_per_v * 2.0 / e.gain_deg_per_v) > o.self_test.max_relative_gain_ci) {
    return {JointStatus::kNotConverged, FailureCause::kGainIntervalTooWide,
            "the gain's 95 % interval is wider than " +
                std::to_string(100.0 * o.self_test.max_relative_gain_ci) + " %"};
  }
  if (std::isfinite(e.torque_residual_rms_n_m) && std::isfinite(e.gravity_moment_n_m) &&
      e.torque_residual_rms_n_m > o.self_test.max_residual_fraction * e.gravity_moment_n_m) {
    return {JointStatus::kNotConverged, FailureCause::kResidualTooLarge,
            "the torque residual is too large for the gravity model"};
  }
  if (o.batch.refine && e.adaptive_gain_available &&
      std::abs(std::abs(e.adaptive_gain_deg_per_v) / std::abs(e.gain_deg_per_v) - 1.0) >
          o.self_test.max_gain_disagreement) {
    return {JointStatus::kNotConverged, FailureCause::kGainsDisagree,
            "the adaptive and batch gains disagree by more than " +
                std::to_string(
                    static_cast<int>(std::lround(100.0 * o.self_test.max_gain_disagreement))) +
                " %"};
  }
  Verdict converged{JointStatus::kConverged, FailureCause::kNone, {}};
  if (e.gain_attempts > 1) {
    converged.reason = "converged on gain phase attempt " + std::to_string(e.gain_attempts) +
                       " (the earlier run had not settled)";
  }
  return converged;
}

}  // namespace gravitas::estimator
