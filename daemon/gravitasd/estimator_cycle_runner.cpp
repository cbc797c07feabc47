#include "daemon/gravitasd/estimator_cycle_runner.hpp"

#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "daemon/cycle/last_calibration.hpp"
#include "daemon/cycle/simulated_cycle.hpp"
#include "daemon/pace/paced_run.hpp"
#include "daemon/service/runner_support.hpp"
#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/unit_variation.hpp"

namespace gravitas::daemon {

namespace {

class EstimatorCycleRunner final : public service::CycleRunner {
 public:
  EstimatorCycleRunner(const service::DaemonConfig& config, const service::DeviceConfig& device)
      : device_(device),
        pace_(service::pace_for(config, device)),
        // The device's seed is its unit (manufacturing variation) and seeds its cycles' noise.
        model_(plant::manufacture_unit(plant::load_device(device.model), device.seed)),
        options_(estimator::options_for(device.method)) {}

  std::optional<estimator::CalibrationResult> run(std::uint64_t cycle, const std::stop_token& stop,
                                                  const service::ProgressFn& progress) override {
    const std::vector<plant::FaultSpec> faults = current_faults();
    last_.reset();
    // The estimator polls `stop` every sample: a stop ends the calibration within one sample
    // period of device time, joints locked.
    service::ProgressForwarder forwarder(progress);
    std::optional<pace::PacedRun> paced;
    auto done = cycle::run_simulated_calibration(
        model_, cycle::cycle_seed(device_.seed, static_cast<std::int64_t>(cycle)), faults, options_,
        stop, &forwarder, service::pace_scope(pace_, paced));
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
    return std::move(result);
  }

  [[nodiscard]] bool can_check() const override { return last_.has(); }

  std::optional<estimator::CheckResult> run_check(std::uint64_t cycle,
                                                  const std::stop_token& stop) override {
    const std::vector<plant::FaultSpec> faults = current_faults();
    const auto last = last_.get();
    if (!last) {
      throw std::logic_error("a quick check of " + device_.id + " without a calibration");
    }
    std::optional<pace::PacedRun> paced;
    auto result = cycle::run_simulated_check(
        model_, cycle::cycle_seed(device_.seed, static_cast<std::int64_t>(cycle)), faults, options_,
        last->result, last->reference, stop, service::pace_scope(pace_, paced));
    if (result.interrupted || stop.stop_requested()) {
      return std::nullopt;
    }
    service::settle_pace(device_.id, cycle, paced, pace_);
    last_pace_ = paced;
    result.device = device_.model;
    return result;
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

  std::optional<pace::PacedRun> take_pace() override { return std::exchange(last_pace_, {}); }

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
  pace::PaceSettings pace_;
  plant::DeviceModel model_;
  estimator::CalibrationOptions options_;
  mutable std::mutex mutex_;
  std::vector<plant::FaultSpec> faults_;
  cycle::LastCalibration last_;
  /// The figures of the cycle that just ended, for take_pace(); only the cycle's thread uses it.
  std::optional<pace::PacedRun> last_pace_;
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
