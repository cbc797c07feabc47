#pragma once
// A runner for testing the service itself (signals, schedule, storage, DDS, commands): it takes
// a configurable wall time, can be interrupted at any point, streams progress, and returns a
// deterministic result seeded by (device seed, cycle), near the two-link truth of the paper's
// Table 1. Injected sensor gain/offset faults shift the result and sensor_stuck / tendon_break
// fail the joint, so command paths can be checked end to end. It runs no physics: select it
// with `daemon.runner = "synthetic"`, never for real health decisions.

#include <memory>

#include "daemon/service/cycle_runner.hpp"

namespace gravitas::daemon::service {

/// Throws std::invalid_argument for a model the plant cannot load.
[[nodiscard]] std::unique_ptr<CycleRunner> make_synthetic_runner(const DaemonConfig& config,
                                                                 const DeviceConfig& device);

/// Joints of the device's model (embedded name or TOML file), via the plant's loader; throws
/// std::invalid_argument naming the device when the model cannot be loaded.
[[nodiscard]] int synthetic_joint_count(const DeviceConfig& device);

}  // namespace gravitas::daemon::service
