#pragma once
// Runs the retention policy in a background thread on its own connection, so the daemon's cycle
// writes never wait for a whole retention pass: each batch is a short transaction of its own.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "daemon/store/history_writer.hpp"
#include "daemon/store/retention.hpp"

namespace gravitas::daemon::store {

class RetentionWorker {
 public:
  /// Called on the worker's thread after every completed pass (e.g. to log what it removed).
  using PassFn = std::function<void(const RetentionReport&)>;

  /// Opens its own writer connection now (so a bad path or policy fails at configuration time)
  /// and runs a pass immediately, then every `interval`.
  RetentionWorker(const std::filesystem::path& database, RetentionPolicy policy,
                  std::chrono::milliseconds interval, StoreOptions options = {},
                  PassFn on_pass = {});
  /// Stops the thread after the current batch and joins it.
  ~RetentionWorker();
  RetentionWorker(const RetentionWorker&) = delete;
  RetentionWorker& operator=(const RetentionWorker&) = delete;

  /// Asks for a pass now instead of at the next interval.
  void run_now();
  /// Blocks until `count` passes have completed in total (or the worker failed), then rethrows
  /// the worker's failure if there was one and returns the report of the last pass.
  RetentionReport wait_for_passes(std::int64_t count);
  /// Rethrows the exception that stopped the worker, if any. The daemon calls this each cycle.
  /// A transient store failure (full disk, I/O error, busy) does not stop the worker: the pass
  /// is tried again at the next interval, and take_transient_failure() hands over its message.
  void check() const;
  /// The message of the last transient failure since the previous call, if any.
  [[nodiscard]] std::optional<std::string> take_transient_failure();

 private:
  void loop();

  HistoryWriter store_;
  RetentionPolicy policy_;
  std::chrono::milliseconds interval_;
  PassFn on_pass_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  bool stop_ = false;
  std::atomic<bool> cancel_{false};
  bool run_requested_ = true;
  std::int64_t passes_ = 0;
  RetentionReport last_report_;
  std::exception_ptr failure_;
  std::optional<std::string> transient_failure_;
  std::thread thread_;
};

}  // namespace gravitas::daemon::store
