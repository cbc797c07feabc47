// The runner of each device: through its driver when it has one, else the configured one (the
// estimator on the built-in simulator, or the synthetic runner).
#include "daemon/driver/driver_cycle_runner.hpp"
#include "daemon/gravitasd/cycle_sink_factory.hpp"
#include "daemon/gravitasd/estimator_cycle_runner.hpp"
#include "daemon/service/synthetic_cycle_runner.hpp"

namespace gravitas::daemon {

std::unique_ptr<service::CycleRunner> make_cycle_runner(const service::DaemonConfig& config,
                                                        const service::DeviceConfig& device) {
  if (!device.driver.empty()) {
    // A device behind a driver is calibrated through it whatever daemon.runner says.
    return driver::make_driver_runner(config, device);
  }
  if (config.runner == service::RunnerKind::kSynthetic) {
    return service::make_synthetic_runner(config, device);
  }
  return make_estimator_runner(config, device);
}

int device_joint_count(const service::DeviceConfig& device) {
  return service::synthetic_joint_count(device);
}

}  // namespace gravitas::daemon
