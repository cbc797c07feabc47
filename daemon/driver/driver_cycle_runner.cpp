#include "daemon/driver/driver_cycle_runner.hpp"

#include <functional>
#include <optional>
#include <stdexcept>
#include <utility>

#include "daemon/cycle/simulated_cycle.hpp"
#include "daemon/driver/driver_hardware.hpp"
#include "daemon/service/calibrating_runner.hpp"
#include "daemon/service/runner_support.hpp"
#include "estimator/calibration.hpp"

namespace gravitas::daemon::driver {

namespace {

class DriverCycleRunner final : public service::CalibratingRunner {
 public:
  DriverCycleRunner(const service::DaemonConfig& config, const service::DeviceConfig& device)
      : CalibratingRunner(device.id, service::pace_for(config, device)),
        device_(device),
        hardware_(DriverLibrary::load(device.driver), device.driver_config, device.description),
        options_(estimator::options_for(device.method)) {}

  std::optional<estimator::CalibrationResult> run(std::uint64_t cycle, const std::stop_token& stop,
                                                  const service::ProgressFn& progress) override {
    start_calibration();
    // A real device has no seed: 0 is recorded. The estimator polls `stop` every sample and
    // asks the driver before it moves each joint; progress streams while it runs.
    service::ProgressForwarder forwarder(progress);
    std::optional<pace::PacedRun> paced;
    cycle::CalibrationWithReference done;
    cycle::in_scope(
        service::pace_scope(pace(), paced), hardware_, [&](plant::HardwareInterface& hardware) {
          done = cycle::calibrate_with_reference(hardware, 0, options_, stop, &forwarder);
        });
    done.result.device = device_.model;
    return finish_calibration(cycle, stop, std::move(done.result), std::move(done.reference),
                              paced);
  }

  std::optional<estimator::CheckResult> run_check(std::uint64_t cycle,
                                                  const std::stop_token& stop) override {
    const auto last = last_calibration();
    std::optional<pace::PacedRun> paced;
    estimator::CheckResult result;
    cycle::in_scope(
        service::pace_scope(pace(), paced), hardware_, [&](plant::HardwareInterface& hardware) {
          result = cycle::check_hardware(hardware, 0, options_, last.result, &last.reference, stop);
        });
    result.device = device_.model;
    return finish_check(cycle, stop, std::move(result), paced);
  }

  [[nodiscard]] int joint_count() const override { return hardware_.joint_count(); }

  calibration::ApplyStatus apply_calibration(const estimator::CalibrationResult& values,
                                             std::uint64_t version) override {
    return hardware_.apply_calibration(values, version);
  }

  std::string inject_fault(const plant::FaultSpec& /*fault*/) override {
    return device_.id + " is driven by the driver " + hardware_.library().path() +
           ": faults are injected into the built-in simulator only (leave out driver)";
  }

  void clear_faults() override {}

 private:
  service::DeviceConfig device_;
  DriverHardware hardware_;
  estimator::CalibrationOptions options_;
};

}  // namespace

std::unique_ptr<service::CycleRunner> make_driver_runner(const service::DaemonConfig& config,
                                                         const service::DeviceConfig& device) {
  try {
    return std::make_unique<DriverCycleRunner>(config, device);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("device " + device.id + ": " + e.what());
  }
}

}  // namespace gravitas::daemon::driver
