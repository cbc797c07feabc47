#pragma once
// What the service asks of a calibration: run one cycle of one device, report progress, honour
// a stop request. One runner per supervised device (it owns that device's simulator).

#include <functional>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <string_view>

#include "daemon/calibration/calibration_version.hpp"
#include "daemon/dds/command.hpp"
#include "daemon/pace/paced_run.hpp"
#include "daemon/service/config.hpp"
#include "estimator/calibration_result.hpp"
#include "estimator/cycle_kind.hpp"
#include "estimator/quick_check.hpp"
#include "plant/fault.hpp"

namespace gravitas::daemon::service {

/// What a cycle does: a full calibration, or the quick check of the last one.
using estimator::CycleKind;

/// Called from the cycle's thread with points of the parameter evolution.
using ProgressFn = std::function<void(const estimator::TracePoint&)>;

class CycleRunner {
 public:
  virtual ~CycleRunner() = default;
  CycleRunner(const CycleRunner&) = delete;
  CycleRunner& operator=(const CycleRunner&) = delete;

  /// Runs one cycle in the calling (worker) thread. A calibration that a stop request, a refusal
  /// of motion or a take-over interrupted comes back with `interrupted` set (the service records
  /// it, or drops it when the daemon stops); nullopt when the runner has nothing to record of a
  /// stopped cycle. Must return within a few hundred milliseconds of a stop request.
  virtual std::optional<estimator::CalibrationResult> run(std::uint64_t cycle,
                                                          const std::stop_token& stop,
                                                          const ProgressFn& progress) = 0;

  /// True when run_check() has something to check against: a calibration converged on every
  /// observable joint and its reference sweep. Thread-safe.
  [[nodiscard]] virtual bool can_check() const { return false; }

  /// Runs one quick check of the device against its last converged calibration and reference,
  /// in the calling (worker) thread; nullopt when `stop` was requested before it completed.
  /// Called only while can_check() (a runner without checks throws std::logic_error).
  virtual std::optional<estimator::CheckResult> run_check(std::uint64_t cycle,
                                                          const std::stop_token& stop);

  /// The device's joints as the runner knows them (a driver describes its device); 0: ask the
  /// device's model file (JointCountFn).
  [[nodiscard]] virtual int joint_count() const { return 0; }

  /// What the paced loop measured in the run() or run_check() that just returned on this
  /// thread (called right after it, by the same thread); nullopt when it was not paced.
  virtual std::optional<pace::PacedRun> take_pace() { return std::nullopt; }

  /// Hands an accepted calibration (calibration::values_of a result) to the device as `version`.
  /// Called from the main thread while no cycle of the device runs. A runner whose device keeps
  /// no calibration (the built-in simulator) answers kNotSupported.
  virtual calibration::ApplyStatus apply_calibration(const estimator::CalibrationResult& values,
                                                     std::uint64_t version);

  /// Queues a fault for the device (joint 0-based, as dds::check_command made it), applied at
  /// the start of the next cycle. Thread-safe. Returns an empty string when accepted, else why
  /// not.
  virtual std::string inject_fault(const plant::FaultSpec& fault) = 0;
  /// Queues removal of every injected fault. Thread-safe.
  virtual void clear_faults() = 0;

 protected:
  CycleRunner() = default;
};

/// Makes the runner `config.runner` names for one device. Throws std::invalid_argument when the
/// device cannot be set up (unknown model, ...).
using RunnerFactory =
    std::function<std::unique_ptr<CycleRunner>(const DaemonConfig&, const DeviceConfig&)>;

/// Number of joints of a device model, needed before its first cycle (command validation).
using JointCountFn = std::function<int(const DeviceConfig&)>;

}  // namespace gravitas::daemon::service
