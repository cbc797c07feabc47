#pragma once
// What the history keeps and for how long. The default keeps results, verdicts and fault events
// forever and parameter traces (the bulk of the file) for 90 days.

#include <chrono>
#include <cstdint>
#include <optional>

namespace gravitas::daemon::store {

struct RetentionPolicy {
  /// Traces of cycles older than this are deleted (the cycle and its results stay); nullopt
  /// keeps every trace.
  std::optional<double> trace_max_age_days = 90.0;
  /// Health verdicts older than this are deleted; nullopt keeps them forever.
  std::optional<double> verdict_max_age_days{};
  /// Whole cycles (results and traces) older than this are deleted; nullopt keeps them forever.
  /// Fault events are always kept; their cycle references become NULL.
  std::optional<double> cycle_max_age_days{};
  /// Cycles (or verdicts) handled per transaction: each batch holds the write lock only briefly,
  /// so the daemon's cycle commits wait at most one batch.
  int batch_size = 20;
  /// Pause between batches, giving a waiting writer the lock.
  std::chrono::milliseconds pause_between_batches{2};
};

struct RetentionReport {
  std::int64_t traces_dropped = 0;  ///< cycles whose trace was deleted
  std::int64_t trace_points_deleted = 0;
  std::int64_t cycles_deleted = 0;
  std::int64_t verdicts_deleted = 0;
  std::int64_t batches = 0;
};

/// Throws std::invalid_argument when a limit is negative or not finite, or the batch size < 1.
void validate(const RetentionPolicy& policy);

}  // namespace gravitas::daemon::store
