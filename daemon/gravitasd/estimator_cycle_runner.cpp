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
#include "daemon/service/log.hpp"
#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/unit_variation.hpp"

namespace gravitas::daemon {

namespace {

// The estimator's progress as the progress stream's samples, while the cycle runs: one at each
// phase change and every simulated second (no parameters: the trace is stored with the result).
class ProgressForwarder final : public estimator::CalibrationObserver {
 public:
  explicit ProgressForwarder(const service::ProgressFn& progress) : progress_(progress) {}
  void on_progress(const estimator::CalibrationProgress& progress) override {
    point_.time_s = progress.time_s;
    point_.joint = progress.joint;
    point_.phase.assign(progress.phase);
    progress_(point_);
  }

 private:
  const service::ProgressFn& progress_;
  estimator::TracePoint point_;
};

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
    ProgressForwarder forwarder(progress);
    std::optional<pace::PacedRun> paced;
    auto done = cycle::run_simulated_calibration(
        model_, cycle::cycle_seed(device_.seed, static_cast<std::int64_t>(cycle)), faults, options_,
        stop, &forwarder, pace_scope(paced));
    auto& result = done.result;
    if (result.interrupted) {
      return std::move(result);  // the service records it, or drops it at shutdown
    }
    if (stop.stop_requested()) {
      return std::nullopt;
    }
    settle_pace(cycle, paced);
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
        last->result, last->reference, stop, pace_scope(paced));
    if (result.interrupted || stop.stop_requested()) {
      return std::nullopt;
    }
    settle_pace(cycle, paced);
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
  // With pace = "realtime" the cycle's plant is paced on a real-time thread (daemon/pace), its
  // figures landing in `out`; else the cycle runs as fast as it can on the calling thread.
  cycle::HardwareScope pace_scope(std::optional<pace::PacedRun>& out) const {
    if (pace_.mode != pace::PaceMode::kRealtime) {
      return {};
    }
    return [this, &out](plant::HardwareInterface& device,
                        const std::function<void(plant::HardwareInterface&)>& body) {
      out = pace::run_paced(device, pace_, body);
    };
  }

  // Logs a paced cycle's figures; throws (the service then records the cycle as failed, ERROR
  // with the reason, nothing stored or diagnosed) when it missed too many deadlines.
  void settle_pace(std::uint64_t cycle, const std::optional<pace::PacedRun>& paced) const {
    if (!paced) {
      return;
    }
    if (!paced->grant.warning.empty()) {
      static std::once_flag warned;
      std::call_once(warned, [&] {
        service::log(
            service::Priority::kWarning,
            "gravitasd: paced mode without full real-time rights: " + paced->grant.warning);
      });
    }
    const std::string figures = pace::describe(*paced);
    service::log(service::Priority::kInfo,
                 device_.id + " cycle " + std::to_string(cycle) + " paced: " + figures);
    if (const auto why = pace::abandon_reason(paced->figures, pace_)) {
      throw std::runtime_error(*why + " (" + figures + ")");
    }
  }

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
