#pragma once
// Per-cycle health verdicts from the calibration's own self-test: the convergence status of
// each joint, how hard the motors worked and how wide the intervals came out. The drift,
// isolation and trend (diagnostics/) are folded in by apply_diagnostics().

#include <cstdint>
#include <vector>

#include "daemon/service/config.hpp"
#include "daemon/service/cycle_sink.hpp"
#include "diagnostics/health.hpp"
#include "estimator/calibration_result.hpp"
#include "idl/gravitas.h"

namespace gravitas::daemon::service {

/// One JointHealth per joint of `result`: ERROR for a joint that did not converge (diverged,
/// saturated, not_converged), WARN for an unobservable joint, a peak current above the
/// threshold or intervals wider than the thresholds, else OK.
[[nodiscard]] std::vector<gravitas::msg::JointHealth> assess_cycle(
    const DeviceConfig& device, const estimator::CalibrationResult& result, std::uint64_t cycle,
    std::int64_t stamp_ns, const Thresholds& thresholds);

/// Folds the diagnostics verdict (drift, isolation, trend) into the per-cycle health:
/// the worse level wins (with its message); hypotheses and trend come from diagnostics.
void apply_diagnostics(std::vector<gravitas::msg::JointHealth>& health,
                       const diagnostics::DeviceHealth& verdict);

/// The same joints marked STALE (level 3) with `reason`, keeping their last estimates.
[[nodiscard]] std::vector<gravitas::msg::JointHealth> mark_stale(
    std::vector<gravitas::msg::JointHealth> health, const std::string& reason,
    std::int64_t stamp_ns);

/// The health as published: store_state names the history store's state; while the store
/// fails every joint is at least ERROR, its message saying the history is not being stored
/// before the verdict's own. The cycle's own verdict (as stored) is the unmarked input.
[[nodiscard]] std::vector<gravitas::msg::JointHealth> mark_store(
    std::vector<gravitas::msg::JointHealth> health, const StoreStatus& store);

/// The device's health when it cannot be calibrated (its model failed to load, or a cycle threw):
/// ERROR with `reason` on every joint of `last` (keeping the last estimates), or, with no last
/// health, on joints 1..`joints` fresh; `joints` 0 (model not loaded) gives one record for the
/// device as a whole, joint 0.
[[nodiscard]] std::vector<gravitas::msg::JointHealth> mark_device_error(
    const DeviceConfig& device, std::vector<gravitas::msg::JointHealth> last, int joints,
    std::uint64_t cycle, const std::string& reason, std::int64_t stamp_ns);

}  // namespace gravitas::daemon::service
