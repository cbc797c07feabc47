#pragma once
// The pure arithmetic of a paced loop (paced_hardware.hpp): which periods missed their
// deadline, and percentiles of the period jitter from a fixed histogram. No clock and no sleep
// here, so tests feed it synthetic timings; all times are integer nanoseconds of one monotonic
// clock.

#include <cstdint>
#include <vector>

namespace gravitas::daemon::pace {

/// What a paced loop measured over one cycle. Durations in seconds.
struct PaceFigures {
  std::int64_t periods = 0;  ///< deadlines that came: paced writes plus skipped periods
  std::int64_t writes = 0;   ///< commands forwarded to the device
  /// Deadlines missed while some joint was free to move: a write that woke later than deadline
  /// + tolerance, a write called after its deadline (the period's work overran), and every
  /// whole period skipped after an overrun.
  std::int64_t misses = 0;
  /// Deadlines missed the same ways while every joint was braked (the estimator's batch fits
  /// between phases run then): nothing moved, so no sample is wrong; not in miss_fraction().
  std::int64_t braked_misses = 0;
  double jitter_p50_s = 0.0;  ///< |actual period - nominal| between consecutive writes
  double jitter_p99_s = 0.0;
  double jitter_max_s = 0.0;
  double worst_latency_s = 0.0;  ///< longest time from read() returning to write() being called
  double elapsed_s = 0.0;        ///< first write to last write, wall (monotonic) time
  double period_s = 0.0;         ///< nominal
  double tolerance_s = 0.0;      ///< a wake-up later than the deadline by more is a miss

  /// misses / periods (0 without periods).
  [[nodiscard]] double miss_fraction() const;
};

/// Whether one period's write missed its deadline: called at `entered_ns` (after the period's
/// work), woken at `woke_ns` (== entered_ns when it was already late and did not sleep).
[[nodiscard]] bool missed_deadline(std::int64_t deadline_ns, std::int64_t entered_ns,
                                   std::int64_t woke_ns, std::int64_t tolerance_ns);

/// Whole periods that passed between `deadline_ns` and a write that went out at `woke_ns`:
/// the deadlines after it that no write can meet any more (0 when woke_ns < deadline + period).
[[nodiscard]] std::int64_t skipped_periods(std::int64_t deadline_ns, std::int64_t woke_ns,
                                           std::int64_t period_ns);

/// Counts of non-negative durations in 1 us bins up to a bound, one overflow bin above it, and
/// the exact maximum. Allocates once, in the constructor; add() never touches the heap.
class DurationHistogram {
 public:
  static constexpr std::int64_t kBinNs = 1000;
  /// Precondition: bound_ns > 0 (durations at or above it land in the overflow bin).
  explicit DurationHistogram(std::int64_t bound_ns);

  /// Adds one duration; a negative one counts as 0.
  void add(std::int64_t duration_ns);
  void clear();

  [[nodiscard]] std::int64_t count() const { return count_; }
  [[nodiscard]] std::int64_t max_ns() const { return max_ns_; }
  /// The smallest bin upper edge at or below which a fraction `q` (0..1] of the durations lie,
  /// never above the exact maximum (so the top percentile of a sample is its maximum); 0 when
  /// empty. A quantile in the overflow bin is the maximum.
  [[nodiscard]] std::int64_t quantile_ns(double q) const;

 private:
  std::vector<std::uint32_t> bins_;  ///< bins_.back() is the overflow bin
  std::int64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

/// Accumulates one cycle's figures period by period. Allocation happens in the constructor.
class PaceStatistics {
 public:
  /// Preconditions: period_ns > 0, tolerance_ns >= 0.
  PaceStatistics(std::int64_t period_ns, std::int64_t tolerance_ns);

  /// The first write of the cycle, at `woke_ns` (no period before it, no deadline to miss).
  void start(std::int64_t woke_ns);
  /// A later write: its deadline, when it was called, when it went out (see missed_deadline),
  /// and whether every joint was braked since the previous write; returns the deadline of the
  /// next write.
  std::int64_t period(std::int64_t deadline_ns, std::int64_t entered_ns, std::int64_t woke_ns,
                      bool braked = false);
  /// A read-to-write latency sample (read() returned, then write() was called this much later).
  void latency(std::int64_t latency_ns);

  [[nodiscard]] std::int64_t period_ns() const { return period_ns_; }
  [[nodiscard]] bool started() const { return started_; }
  [[nodiscard]] PaceFigures figures() const;

 private:
  std::int64_t period_ns_;
  std::int64_t tolerance_ns_;
  bool started_ = false;
  std::int64_t first_ns_ = 0;
  std::int64_t last_ns_ = 0;
  std::int64_t periods_ = 0;
  std::int64_t writes_ = 0;
  std::int64_t misses_ = 0;
  std::int64_t braked_misses_ = 0;
  std::int64_t worst_latency_ns_ = 0;
  DurationHistogram jitter_;
};

}  // namespace gravitas::daemon::pace
