#include "estimator/failure_cause.hpp"

namespace gravitas::estimator {

std::string_view to_string(FailureCause cause) {
  switch (cause) {
    case FailureCause::kNone:
      return "none";
    case FailureCause::kEndStop:
      return "end_stop";
    case FailureCause::kSensorStuck:
      return "sensor_stuck";
    case FailureCause::kTrackingDiverged:
      return "tracking_diverged";
    case FailureCause::kEstimateDiverged:
      return "estimate_diverged";
    case FailureCause::kTendonAntagonism:
      return "tendon_antagonism";
    case FailureCause::kInvalidSamples:
      return "invalid_samples";
    case FailureCause::kCurrentSaturated:
      return "current_saturated";
    case FailureCause::kGainPhaseIncomplete:
      return "gain_phase_incomplete";
    case FailureCause::kGainNotFound:
      return "gain_not_found";
    case FailureCause::kNotSettled:
      return "not_settled";
    case FailureCause::kOffsetFitFailed:
      return "offset_fit_failed";
    case FailureCause::kGainIntervalTooWide:
      return "gain_interval_too_wide";
    case FailureCause::kResidualTooLarge:
      return "residual_too_large";
    case FailureCause::kGainsDisagree:
      return "gains_disagree";
    case FailureCause::kGravityTooSmall:
      return "gravity_too_small";
    case FailureCause::kOffsetNotIdentifiable:
      return "offset_not_identifiable";
    case FailureCause::kStructurallyUnobservable:
      return "structurally_unobservable";
    case FailureCause::kHardwareRefused:
      return "hardware_refused";
    case FailureCause::kVelocityLimit:
      return "velocity_limit";
  }
  return "unknown";
}

std::optional<FailureCause> failure_cause_from_string(std::string_view name) {
  for (const FailureCause c : kAllFailureCauses) {
    if (to_string(c) == name) return c;
  }
  return std::nullopt;
}

}  // namespace gravitas::estimator
