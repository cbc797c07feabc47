#pragma once
// What every runner that calibrates through the estimator shares (the built-in simulator's and
// a driver's): what a calibration or a quick check comes back as once it returned (interrupted
// ones recorded, stopped ones dropped, the paced loop's figures settled), the last converged
// calibration its checks compare with, and those figures for take_pace().

#include <cstdint>
#include <optional>
#include <stop_token>
#include <string>

#include "daemon/pace/paced_run.hpp"
#include "daemon/service/cycle_runner.hpp"
#include "daemon/service/last_calibration.hpp"

namespace gravitas::daemon::service {

class CalibratingRunner : public CycleRunner {
 public:
  [[nodiscard]] bool can_check() const override { return last_.has(); }
  std::optional<pace::PacedRun> take_pace() override;

 protected:
  CalibratingRunner(std::string device_id, pace::PaceSettings pace);

  [[nodiscard]] const std::string& device_id() const { return device_id_; }
  [[nodiscard]] const pace::PaceSettings& pace() const { return pace_; }

  /// Before a calibration: whatever it finds replaces what checks compare with.
  void start_calibration() { last_.reset(); }
  /// What checks compare with; throws std::logic_error when there is nothing (can_check()).
  [[nodiscard]] LastCalibration::Entry last_calibration() const;

  /// A calibration that returned: an interrupted one as it is (the service records it), nothing
  /// when stopped, else `result` after the paced figures were settled (settle_pace may throw)
  /// and, with `reference`, kept for the checks.
  std::optional<estimator::CalibrationResult> finish_calibration(
      std::uint64_t cycle, const std::stop_token& stop, estimator::CalibrationResult result,
      std::optional<estimator::CheckResult> reference, const std::optional<pace::PacedRun>& paced);
  /// A quick check that returned: nothing when interrupted or stopped, else `result`.
  std::optional<estimator::CheckResult> finish_check(std::uint64_t cycle,
                                                     const std::stop_token& stop,
                                                     estimator::CheckResult result,
                                                     const std::optional<pace::PacedRun>& paced);

 private:
  std::string device_id_;
  pace::PaceSettings pace_;
  LastCalibration last_;
  /// The figures of the cycle that just ended, for take_pace(); only the cycle's thread uses it.
  std::optional<pace::PacedRun> last_pace_;
};

}  // namespace gravitas::daemon::service
