#pragma once
// One calibration cycle on a simulated device: build the plant for this cycle's seed, apply the
// faults in effect, run the estimator. The daemon and the fault-injection harness both call this,
// so the harness measures exactly what the daemon does.

#include <cstdint>
#include <functional>
#include <optional>
#include <stop_token>
#include <vector>

#include "estimator/calibration.hpp"
#include "estimator/calibration_result.hpp"
#include "estimator/quick_check.hpp"
#include "plant/device_model.hpp"
#include "plant/fault.hpp"
#include "plant/hardware_interface.hpp"

namespace gravitas::daemon::cycle {

/// A fault in effect for a whole cycle: the plant's step profile from t = 0, `joint` 0-based.
[[nodiscard]] inline plant::FaultSpec whole_cycle_fault(plant::FaultKind kind, int joint,
                                                        double magnitude) {
  plant::FaultSpec fault;
  fault.kind = kind;
  fault.joint = joint;
  fault.magnitude = magnitude;
  return fault;
}

/// How a cycle uses its device: calls `body` once with the device it is to use. A runner's
/// decorator (the daemon's pacing, daemon/pace) wraps `device` and may run `body` on a thread
/// of its own; an empty scope calls body(device) in the calling thread.
using HardwareScope = std::function<void(
    plant::HardwareInterface& device, const std::function<void(plant::HardwareInterface&)>& body)>;

/// Calls `body` with `device` inside `scope` (directly when the scope is empty).
void in_scope(const HardwareScope& scope, plant::HardwareInterface& device,
              const std::function<void(plant::HardwareInterface&)>& body);

/// Plant noise seed of cycle `cycle` of a device seeded `device_seed`: distinct per cycle and
/// per device, reproducible.
[[nodiscard]] std::uint64_t cycle_seed(std::uint64_t device_seed, std::int64_t cycle);

/// Runs one cycle with `faults` injected into the plant before it starts (joints 0-based; the
/// daemon and the harness pass steps from t = 0, in effect for the whole cycle). Throws
/// std::invalid_argument only for a fault that does not fit the device; everything that goes wrong
/// physically ends up in the result's verdicts. A requested `stop` ends the calibration within a
/// sample; the result is then `interrupted`. `observer` (optional) hears the calibration's
/// progress (estimator/calibration.hpp).
[[nodiscard]] estimator::CalibrationResult run_simulated_cycle(
    const plant::DeviceModel& device, std::uint64_t seed,
    const std::vector<plant::FaultSpec>& faults, const estimator::CalibrationOptions& options,
    const std::stop_token& stop = {}, estimator::CalibrationObserver* observer = nullptr);

/// A full calibration with the reference sweep of the quick check taken on the same plant right
/// after it (estimator/quick_check.hpp).
struct CalibrationWithReference {
  estimator::CalibrationResult result;
  /// The reference sweep; nullopt when the calibration was interrupted or the sweep did not pass
  /// (nothing to check against: the next cycle calibrates again).
  std::optional<estimator::CheckResult> reference;
};

/// A full calibration of any device behind the hardware interface (the simulator of one cycle,
/// a driver's device), `seed` recorded with it; its wall time measured.
[[nodiscard]] estimator::CalibrationResult calibrate_hardware(
    plant::HardwareInterface& hardware, std::uint64_t seed,
    const estimator::CalibrationOptions& options, const std::stop_token& stop = {},
    estimator::CalibrationObserver* observer = nullptr);

/// The quick check of `last` (a calibration by `options`) on `hardware`; `reference` null takes
/// the reference sweep itself.
[[nodiscard]] estimator::CheckResult check_hardware(plant::HardwareInterface& hardware,
                                                    std::uint64_t seed,
                                                    const estimator::CalibrationOptions& options,
                                                    const estimator::CalibrationResult& last,
                                                    const estimator::CheckResult* reference,
                                                    const std::stop_token& stop = {});

/// calibrate_hardware(), then the reference sweep on the same device unless interrupted.
[[nodiscard]] CalibrationWithReference calibrate_with_reference(
    plant::HardwareInterface& hardware, std::uint64_t seed,
    const estimator::CalibrationOptions& options, const std::stop_token& stop = {},
    estimator::CalibrationObserver* observer = nullptr);

/// run_simulated_cycle(), then the reference sweep on the same plant unless interrupted, both
/// inside one `scope`.
[[nodiscard]] CalibrationWithReference run_simulated_calibration(
    const plant::DeviceModel& device, std::uint64_t seed,
    const std::vector<plant::FaultSpec>& faults, const estimator::CalibrationOptions& options,
    const std::stop_token& stop = {}, estimator::CalibrationObserver* observer = nullptr,
    const HardwareScope& scope = {});

/// The quick check of `last` (a calibration by `options` of this device) against `reference`,
/// on a fresh plant of the device seeded `seed` with `faults` injected, as a later cycle finds
/// it. Throws std::invalid_argument only for a fault that does not fit the device. A requested
/// `stop` ends it within a sample; the result is then `interrupted`. The plant is used inside
/// `scope`.
[[nodiscard]] estimator::CheckResult run_simulated_check(
    const plant::DeviceModel& device, std::uint64_t seed,
    const std::vector<plant::FaultSpec>& faults, const estimator::CalibrationOptions& options,
    const estimator::CalibrationResult& last, const estimator::CheckResult& reference,
    const std::stop_token& stop = {}, const HardwareScope& scope = {});

}  // namespace gravitas::daemon::cycle
