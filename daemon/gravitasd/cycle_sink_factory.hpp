#pragma once
// The store and the runners gravitasd wires into the service.

#include <memory>

#include "daemon/service/cycle_runner.hpp"
#include "daemon/service/cycle_sink.hpp"

namespace gravitas::daemon {

[[nodiscard]] std::unique_ptr<service::CycleSink> make_cycle_sink(
    const service::DaemonConfig& config);

[[nodiscard]] std::unique_ptr<service::CycleRunner> make_cycle_runner(
    const service::DaemonConfig& config, const service::DeviceConfig& device);

[[nodiscard]] int device_joint_count(const service::DeviceConfig& device);

}  // namespace gravitas::daemon
