#include "daemon/driver/driver_cycle_runner.hpp"

#include <functional>
#include <optional>
#include <stdexcept>
#include <utility>

#include "daemon/cycle/last_calibration.hpp"
#include "daemon/cycle/simulated_cycle.hpp"
#include "daemon/driver/driver_hardware.hpp"
#include "daemon/service/runner_support.hpp"
#include "estimator/calibration.hpp"

namespace gravitas::daemon::driver {

namespace {

class DriverCycleRunner final : public service::CycleRunner {
 public:
  DriverCycleRunner(const service::DaemonConfig& config, const service::DeviceConfig& device)
      : device_(device),
        pace_(service::pace_for(config, device)),
        hardware_(DriverLibrary::load(device.driver), device.driver_config, device.description),
        options_(estimator::options_for(device.method)) {}

  std::optional<estimator::CalibrationResult> run(std::uint64_t cycle, const std::stop_token& stop,
                                                  const service::ProgressFn& progress) override {
    last_.reset();
    // A real device has no seed: 0 is recorded. The estimator polls `stop` every sample and
    // asks the driver before it moves each joint; progress streams while it runs.
    service::ProgressForwarder forwarder(progress);
    std::optional<pace::PacedRun> paced;
    cycle::CalibrationWithReference done;
    cycle::in_scope(
        service::pace_scope(pace_, paced), hardware_, [&](plant::HardwareInterface& hardware) {
          done = cycle::calibrate_with_reference(hardware, 0, options_, stop, &forwarder);
        });
    auto& result = done.result;
    if (result.interrupted) {
      return std::move(result);  // the service records it, or drops it at shutdown
    }
    if (stop.stop_requested()) {
      return std::nullopt;
    }
    service::settle_pace(device_.id, cycle, paced, pace_);
    last_pace_ = paced;
    if (done.reference) {
      last_.set(result, std::move(*done.reference));
    }
    result.device = device_.model;
    return std::move(result);
  }

  [[nodiscard]] bool can_check() const override { return last_.has(); }

  std::optional<estimator::CheckResult> run_check(std::uint64_t cycle,
                                                  const std::stop_token& stop) override {
    const auto last = last_.get();
    if (!last) {
      throw std::logic_error("a quick check of " + device_.id + " without a calibration");
    }
    std::optional<pace::PacedRun> paced;
    estimator::CheckResult result;
    cycle::in_scope(
        service::pace_scope(pace_, paced), hardware_, [&](plant::HardwareInterface& hardware) {
          result =
              cycle::check_hardware(hardware, 0, options_, last->result, &last->reference, stop);
        });
    if (result.interrupted || stop.stop_requested()) {
      return std::nullopt;
    }
    service::settle_pace(device_.id, cycle, paced, pace_);
    last_pace_ = paced;
    result.device = device_.model;
    return result;
  }

  std::optional<pace::PacedRun> take_pace() override { return std::exchange(last_pace_, {}); }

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
  pace::PaceSettings pace_;
  DriverHardware hardware_;
  estimator::CalibrationOptions options_;
  cycle::LastCalibration last_;
  /// The figures of the cycle that just ended, for take_pace(); only the cycle's thread uses it.
  std::optional<pace::PacedRun> last_pace_;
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
