#pragma once
// The cycles that run at once: at most `size` threads calibrate (one CycleWorker each, one
// device each), the main loop alone stores and publishes what they hand back. A cycle that
// overruns its timeout is abandoned: asked to stop, moved out of the pool (its thread no longer
// counts against the size) and reported; its outcome, whenever the thread ends, is discarded.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daemon/service/cycle_worker.hpp"
#include "daemon/service/event_fd.hpp"

namespace gravitas::daemon::service {

/// A cycle whose thread has ended.
struct FinishedCycle {
  std::string device_id;
  std::uint64_t cycle = 0;
  std::int64_t started_ns = 0;
  CycleWorker::Clock::time_point started;
  CycleOutcome outcome;
  bool abandoned = false;  ///< it had overrun its timeout; its outcome is not to be used
};

/// A cycle that has just been abandoned.
struct OverdueCycle {
  std::string device_id;
  std::uint64_t cycle = 0;
  std::chrono::milliseconds ran{0};
};

class CyclePool {
 public:
  using Clock = CycleWorker::Clock;

  /// `size` 0: one per core (std::thread::hardware_concurrency, at least 1).
  explicit CyclePool(unsigned size);

  [[nodiscard]] unsigned size() const { return size_; }
  [[nodiscard]] bool full() const { return running_.size() >= size_; }
  /// No cycle running (abandoned ones may still be unwinding).
  [[nodiscard]] bool none_running() const { return running_.empty(); }
  [[nodiscard]] bool idle() const { return running_.empty() && abandoned_.empty(); }
  /// Readable (poll POLLIN) when a cycle may have ended.
  [[nodiscard]] int fd() const { return done_.fd(); }

  /// Starts a cycle of `kind`; the runner is kept alive until its thread ends. Only when !full().
  void start(std::string device_id, std::uint64_t cycle, std::shared_ptr<CycleRunner> runner,
             ProgressFn progress, CycleKind kind = CycleKind::kCalibration);
  /// Every cycle whose thread has ended, running or abandoned, in start order.
  [[nodiscard]] std::vector<FinishedCycle> take_finished();
  /// Abandons every running cycle that started `timeout` or longer before `now`.
  [[nodiscard]] std::vector<OverdueCycle> abandon_overdue(Clock::time_point now,
                                                          std::chrono::milliseconds timeout);
  /// When the next running cycle reaches `timeout`; nullopt when none runs.
  [[nodiscard]] std::optional<Clock::time_point> next_timeout(
      std::chrono::milliseconds timeout) const;
  /// Asks the running cycle of `device_id` to stop; false when none of it runs.
  bool request_stop(const std::string& device_id);
  /// Asks every cycle to stop and waits until `deadline` for their threads; true when all ended,
  /// false when some still run. The cycles that ended meanwhile are appended to `ended`.
  bool stop_all(Clock::time_point deadline, std::vector<FinishedCycle>& ended);

 private:
  struct Entry {
    std::string device_id;
    std::shared_ptr<CycleRunner> runner;  // outlives the worker's thread
    std::unique_ptr<CycleWorker> worker;
  };

  unsigned size_;
  EventFd done_;
  std::vector<Entry> running_;
  std::vector<Entry> abandoned_;
};

/// The time from one start of a device's cycle to the next: `interval` moved by up to
/// `jitter` x interval either way, by a value seeded from the device id and the cycle, so that
/// devices with the same interval drift apart instead of calibrating in lock-step.
[[nodiscard]] std::chrono::milliseconds jittered_interval(std::chrono::milliseconds interval,
                                                          double jitter,
                                                          const std::string& device_id,
                                                          std::uint64_t cycle);

}  // namespace gravitas::daemon::service
