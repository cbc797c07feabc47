#pragma once
// Why a joint's self-test did not converge, as a type: diagnostics map a cause to fault
// hypotheses from a table, and no decision anywhere reads the human-readable reason. The names
// are the JSON, store and DDS form (one table, here).

#include <cstdint>
#include <optional>
#include <string_view>

namespace gravitas::estimator {

enum class FailureCause : std::uint8_t {
  kNone,                      ///< "none": converged (or not calibrated at all)
  kEndStop,                   ///< "end_stop": held on an end stop while commanded away
  kSensorStuck,               ///< "sensor_stuck": the reading did not follow a commanded motion
  kTrackingDiverged,          ///< "tracking_diverged": tracking error above its limit too long
  kEstimateDiverged,          ///< "estimate_diverged": adaptive estimates grew without bound
  kTendonAntagonism,          ///< "tendon_antagonism": a tendon of the pair does not pull
  kInvalidSamples,            ///< "invalid_samples": too many invalid or saturated sensor samples
  kCurrentSaturated,          ///< "current_saturated": motors at their current limit too long
  kGainPhaseIncomplete,       ///< "gain_phase_incomplete": the gain phase ended early
  kGainNotFound,              ///< "gain_not_found": no gain fits the recorded motion
  kNotSettled,                ///< "not_settled": estimates still changing at the end
  kOffsetFitFailed,           ///< "offset_fit_failed"
  kGainIntervalTooWide,       ///< "gain_interval_too_wide"
  kResidualTooLarge,          ///< "residual_too_large": the gravity model does not explain torque
  kGainsDisagree,             ///< "gains_disagree": adaptive and batch gains differ by > 5 %
  kGravityTooSmall,           ///< "gravity_too_small": unobservable, gravity barely loads the joint
  kOffsetNotIdentifiable,     ///< "offset_not_identifiable": unobservable offset
  kStructurallyUnobservable,  ///< "structurally_unobservable": no pose lets gravity load it
  kHardwareRefused,           ///< "hardware_refused": the device refused a lock, unlock or command
  kVelocityLimit,  ///< "velocity_limit": the joint moved faster than its stated limit; braked
};

inline constexpr FailureCause kAllFailureCauses[] = {
    FailureCause::kNone,
    FailureCause::kEndStop,
    FailureCause::kSensorStuck,
    FailureCause::kTrackingDiverged,
    FailureCause::kEstimateDiverged,
    FailureCause::kTendonAntagonism,
    FailureCause::kInvalidSamples,
    FailureCause::kCurrentSaturated,
    FailureCause::kGainPhaseIncomplete,
    FailureCause::kGainNotFound,
    FailureCause::kNotSettled,
    FailureCause::kOffsetFitFailed,
    FailureCause::kGainIntervalTooWide,
    FailureCause::kResidualTooLarge,
    FailureCause::kGainsDisagree,
    FailureCause::kGravityTooSmall,
    FailureCause::kOffsetNotIdentifiable,
    FailureCause::kStructurallyUnobservable,
    FailureCause::kHardwareRefused,
    FailureCause::kVelocityLimit,
};

[[nodiscard]] std::string_view to_string(FailureCause cause);
[[nodiscard]] std::optional<FailureCause> failure_cause_from_string(std::string_view name);

}  // namespace gravitas::estimator
