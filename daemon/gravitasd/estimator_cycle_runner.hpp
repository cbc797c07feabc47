#pragma once
// The real cycle: the estimator's full calibration of the device's simulator, through the cycle
// function the fault-injection harness uses too (daemon/cycle), so the harness measures what the
// daemon does.

#include <memory>

#include "daemon/service/cycle_runner.hpp"

namespace gravitas::daemon {

/// Throws std::invalid_argument when the model cannot be loaded or the method is unknown.
[[nodiscard]] std::unique_ptr<service::CycleRunner> make_estimator_runner(
    const service::DaemonConfig& config, const service::DeviceConfig& device);

}  // namespace gravitas::daemon
