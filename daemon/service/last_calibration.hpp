#pragma once
// What a device's quick checks compare with: its last converged calibration and the reference
// sweep taken right after it. Kept by CalibratingRunner; written by the cycle's thread, read
// by the main loop (can_check), hence the mutex.

#include <mutex>
#include <optional>
#include <utility>

#include "estimator/calibration_result.hpp"
#include "estimator/quick_check.hpp"

namespace gravitas::daemon::service {

class LastCalibration {
 public:
  struct Entry {
    estimator::CalibrationResult result;  ///< converged, with its reference sweep passed
    estimator::CheckResult reference;
  };

  /// A new calibration starts: whatever it finds replaces what checks compare with.
  void reset() {
    std::lock_guard lock(mutex_);
    entry_.reset();
  }
  void set(const estimator::CalibrationResult& result, estimator::CheckResult reference) {
    std::lock_guard lock(mutex_);
    entry_ = Entry{result, std::move(reference)};
  }
  [[nodiscard]] bool has() const {
    std::lock_guard lock(mutex_);
    return entry_.has_value();
  }
  [[nodiscard]] std::optional<Entry> get() const {
    std::lock_guard lock(mutex_);
    return entry_;
  }

 private:
  mutable std::mutex mutex_;
  std::optional<Entry> entry_;  ///< empty: calibrate next
};

}  // namespace gravitas::daemon::service
