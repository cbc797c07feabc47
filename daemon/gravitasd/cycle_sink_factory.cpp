#include "daemon/gravitasd/cycle_sink_factory.hpp"

#include <stdexcept>

#include "daemon/service/log.hpp"
#include "daemon/service/synthetic_cycle_runner.hpp"

namespace gravitas::daemon {

namespace {

// gravitas_store (issue 4) is not on main yet; until it is, completed cycles are announced in
// the log and on DDS but not kept. This class goes away when the store is wired in.
class UnstoredCycleSink final : public service::CycleSink {
 public:
  explicit UnstoredCycleSink(std::string path) : path_(std::move(path)) {
    service::log(service::Priority::kWarning,
                 "history store not built into this gravitasd yet: cycles are published but not "
                 "stored (would go to " +
                     path_ + ")");
  }
  void store(const service::CompletedCycle& cycle) override {
    service::log(service::Priority::kDebug, "cycle " + std::to_string(cycle.cycle) + " of " +
                                                cycle.device->id + " not stored (no store)");
  }

 private:
  std::string path_;
};

}  // namespace

std::unique_ptr<service::CycleSink> make_cycle_sink(const service::DaemonConfig& config) {
  return std::make_unique<UnstoredCycleSink>(config.storage_path);
}

std::unique_ptr<service::CycleRunner> make_cycle_runner(const service::DaemonConfig& config,
                                                        const service::DeviceConfig& device) {
  if (config.runner == "synthetic") {
    return service::make_synthetic_runner(config, device);
  }
  throw std::invalid_argument(
      "daemon.runner = \"estimator\": the estimator's calibration is not built into this "
      "gravitasd yet; use runner = \"synthetic\" (or --runner synthetic) until it is");
}

int device_joint_count(const service::DeviceConfig& device) {
  return service::synthetic_joint_count(device);
}

}  // namespace gravitas::daemon
