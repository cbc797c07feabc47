#include "daemon/driver/driver_cycle_runner.hpp"

#include <stdexcept>
#include <utility>

#include "daemon/cycle/last_calibration.hpp"
#include "daemon/cycle/simulated_cycle.hpp"
#include "daemon/driver/driver_hardware.hpp"
#include "estimator/calibration.hpp"

namespace gravitas::daemon::driver {

namespace {

class DriverCycleRunner final : public service::CycleRunner {
 public:
  explicit DriverCycleRunner(const service::DeviceConfig& device)
      : device_(device),
        hardware_(DriverLibrary::load(device.driver), device.driver_config, device.description),
        options_(estimator::options_for(device.method)) {}

  std::optional<estimator::CalibrationResult> run(std::uint64_t /*cycle*/,
                                                  const std::stop_token& stop,
                                                  const service::ProgressFn& progress) override {
    last_.reset();
    // A real device has no seed: 0 is recorded. The estimator polls `stop` every sample and
    // asks the driver before it moves each joint.
    auto done = cycle::calibrate_with_reference(hardware_, 0, options_, stop);
    auto& result = done.result;
    if (result.interrupted) {
      return std::move(result);
    }
    if (stop.stop_requested()) {
      return std::nullopt;
    }
    for (const auto& point : result.trace) {
      if (stop.stop_requested()) {
        return std::nullopt;
      }
      progress(point);
    }
    if (done.reference) {
      last_.set(result, std::move(*done.reference));
    }
    result.device = device_.model;
    return std::move(result);
  }

  [[nodiscard]] bool can_check() const override { return last_.has(); }

  std::optional<estimator::CheckResult> run_check(std::uint64_t /*cycle*/,
                                                  const std::stop_token& stop) override {
    const auto last = last_.get();
    if (!last) {
      throw std::logic_error("a quick check of " + device_.id + " without a calibration");
    }
    auto result =
        cycle::check_hardware(hardware_, 0, options_, last->result, &last->reference, stop);
    if (result.interrupted || stop.stop_requested()) {
      return std::nullopt;
    }
    result.device = device_.model;
    return result;
  }

  [[nodiscard]] int joint_count() const override { return hardware_.joint_count(); }

  std::string inject_fault(const plant::FaultSpec& /*fault*/) override {
    return device_.id + " is driven by the driver " + hardware_.library().path() +
           ": faults are injected into the built-in simulator only (leave out driver)";
  }

  void clear_faults() override {}

 private:
  service::DeviceConfig device_;
  DriverHardware hardware_;
  estimator::CalibrationOptions options_;
  cycle::LastCalibration last_;
};

}  // namespace

std::unique_ptr<service::CycleRunner> make_driver_runner(const service::DeviceConfig& device) {
  try {
    return std::make_unique<DriverCycleRunner>(device);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("device " + device.id + ": " + e.what());
  }
}

}  // namespace gravitas::daemon::driver
