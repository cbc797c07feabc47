#include "daemon/gravitasd/estimator_cycle_runner.hpp"

#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "daemon/cycle/simulated_cycle.hpp"
#include "daemon/pace/paced_run.hpp"
#include "daemon/service/calibrating_runner.hpp"
#include "daemon/service/runner_support.hpp"
#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/unit_variation.hpp"

namespace gravitas::daemon {

namespace {

class EstimatorCycleRunner final : public service::CalibratingRunner {
 public:
  EstimatorCycleRunner(const service::DaemonConfig& config, const service::DeviceConfig& device)
      : CalibratingRunner(device.id, service::pace_for(config, device)),
        device_(device),
        // The device's seed is its unit (manufacturing variation) and seeds its cycles' noise.
        model_(plant::manufacture_unit(plant::load_device(device.model), device.seed)),
        options_(estimator::options_for(device.method)) {}

  std::optional<estimator::CalibrationResult> run(std::uint64_t cycle, const std::stop_token& stop,
                                                  const service::ProgressFn& progress) override {
    const std::vector<plant::FaultSpec> faults = current_faults();
    start_calibration();
    // The estimator polls `stop` every sample: a stop ends the calibration within one sample
    // period of device time, joints locked.
    service::ProgressForwarder forwarder(progress);
    std::optional<pace::PacedRun> paced;
    auto done = cycle::run_simulated_calibration(
        model_, cycle::cycle_seed(device_.seed, static_cast<std::int64_t>(cycle)), faults, options_,
        stop, &forwarder, service::pace_scope(pace(), paced));
    return finish_calibration(cycle, stop, std::move(done.result), std::move(done.reference),
                              paced);
  }

  std::optional<estimator::CheckResult> run_check(std::uint64_t cycle,
                                                  const std::stop_token& stop) override {
    const std::vector<plant::FaultSpec> faults = current_faults();
    const auto last = last_calibration();
    std::optional<pace::PacedRun> paced;
    auto result = cycle::run_simulated_check(
        model_, cycle::cycle_seed(device_.seed, static_cast<std::int64_t>(cycle)), faults, options_,
        last.result, last.reference, stop, service::pace_scope(pace(), paced));
    result.device = device_.model;
    return finish_check(cycle, stop, std::move(result), paced);
  }

  std::string inject_fault(const plant::FaultSpec& fault) override {
    if (fault.profile != plant::FaultProfile::kStep || fault.onset_s != 0.0) {
      return "gravitasd applies a fault to whole cycles (step from the start of each cycle); "
             "for a ramp, inject increasing magnitudes cycle by cycle";
    }
    if (fault.joint < 0 || fault.joint >= model_.description.joint_count()) {
      return "joint " + std::to_string(fault.joint + 1) + " is not a joint of " + device_.id;
    }
    std::lock_guard lock(mutex_);
    std::erase_if(faults_, [&](const plant::FaultSpec& f) {
      return f.kind == fault.kind && f.joint == fault.joint;
    });
    faults_.push_back(fault);
    return {};
  }

  void clear_faults() override {
    std::lock_guard lock(mutex_);
    faults_.clear();
  }

 private:
  std::vector<plant::FaultSpec> current_faults() const {
    std::lock_guard lock(mutex_);
    return faults_;
  }

  service::DeviceConfig device_;
  plant::DeviceModel model_;
  estimator::CalibrationOptions options_;
  mutable std::mutex mutex_;
  std::vector<plant::FaultSpec> faults_;
};

}  // namespace

std::unique_ptr<service::CycleRunner> make_estimator_runner(const service::DaemonConfig& config,
                                                            const service::DeviceConfig& device) {
  try {
    return std::make_unique<EstimatorCycleRunner>(config, device);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("device " + device.id + ": " + e.what());
  }
}

}  // namespace gravitas::daemon
