#pragma once
// The cycles of a device behind a driver plugin: the estimator's full calibration and quick
// check through the driver's hardware interface, the same procedure and code path as the
// built-in simulator's (daemon/cycle). The device is opened when the runner is made (daemon start
// or SIGHUP) and closed, braked, when it is dropped.

#include <memory>

#include "daemon/service/cycle_runner.hpp"

namespace gravitas::daemon::driver {

/// Loads `device.driver`, opens the device with `device.driver_config` and describes it. Throws
/// std::invalid_argument naming the device and the driver when any of it fails.
/// Its pace is the device's (service::pace_for).
[[nodiscard]] std::unique_ptr<service::CycleRunner> make_driver_runner(
    const service::DaemonConfig& config, const service::DeviceConfig& device);

}  // namespace gravitas::daemon::driver
