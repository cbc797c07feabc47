#pragma once
// One cycle of one device on its own thread. The thread only runs the device's runner (and
// streams progress through the callback); it hands the outcome back under a mutex and wakes the
// main loop through an eventfd, which alone stores and publishes.

#include <chrono>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "daemon/service/cycle_runner.hpp"
#include "daemon/time/unix_time.hpp"

namespace gravitas::daemon::service {

/// What a cycle's thread hands back.
struct CycleOutcome {
  CycleKind kind = CycleKind::kCalibration;
  /// Of a calibration; nullopt: abandoned (stop requested), or a check cycle.
  std::optional<estimator::CalibrationResult> result;
  std::optional<estimator::CheckResult> check;  ///< of a check; nullopt: abandoned, or not one
  std::exception_ptr error;                     ///< the runner threw
  std::optional<pace::PacedRun> pace;           ///< the cycle's pace figures, when paced
};

class CycleWorker {
 public:
  using Clock = std::chrono::steady_clock;

  /// Starts cycle `cycle` of `kind` on `runner` (which must outlive the worker); writes 1 to
  /// `done_fd` (an eventfd) when the cycle ends.
  CycleWorker(std::uint64_t cycle, CycleRunner& runner, ProgressFn progress, int done_fd,
              CycleKind kind = CycleKind::kCalibration);
  /// Asks the cycle to stop and joins it (std::jthread).
  ~CycleWorker() = default;
  CycleWorker(const CycleWorker&) = delete;
  CycleWorker& operator=(const CycleWorker&) = delete;

  [[nodiscard]] std::uint64_t cycle() const { return cycle_; }
  [[nodiscard]] std::int64_t started_ns() const { return started_ns_; }
  [[nodiscard]] Clock::time_point started() const { return started_; }

  [[nodiscard]] bool finished() const;
  /// Joins the thread and returns its outcome; only once finished() is true.
  [[nodiscard]] CycleOutcome take();
  void request_stop() { thread_.request_stop(); }

 private:
  std::uint64_t cycle_;
  std::int64_t started_ns_;
  Clock::time_point started_;
  mutable std::mutex mutex_;
  bool finished_ = false;
  CycleOutcome outcome_;
  std::jthread thread_;  // last: started once everything above exists
};

using time::now_unix_ns;

}  // namespace gravitas::daemon::service
