// The paced loop's arithmetic on synthetic timings (no clock, no sleep).

#include "daemon/pace/pace_statistics.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace gravitas::daemon::pace {
namespace {

constexpr std::int64_t kPeriod = 1'000'000;  // 1 ms
constexpr std::int64_t kTolerance = 200'000;

TEST(MissedDeadline, OnTimeAndWithinToleranceIsNoMiss) {
  EXPECT_FALSE(missed_deadline(10'000, 5'000, 10'000, kTolerance));
  EXPECT_FALSE(missed_deadline(10'000, 5'000, 10'000 + kTolerance, kTolerance));
}

TEST(MissedDeadline, LateWakeOrOverrunIsAMiss) {
  EXPECT_TRUE(missed_deadline(10'000, 5'000, 10'001 + kTolerance, kTolerance));
  // Called after the deadline: the work overran even though it "woke" (did not sleep) in time.
  EXPECT_TRUE(missed_deadline(10'000, 10'001, 10'001, kTolerance));
}

TEST(SkippedPeriods, CountsWholePeriodsPassed) {
  EXPECT_EQ(skipped_periods(0, -5, kPeriod), 0);
  EXPECT_EQ(skipped_periods(0, kPeriod - 1, kPeriod), 0);
  EXPECT_EQ(skipped_periods(0, kPeriod, kPeriod), 1);
  EXPECT_EQ(skipped_periods(0, 3 * kPeriod + 5, kPeriod), 3);
}

TEST(DurationHistogram, QuantilesAreBinUpperEdgesCappedByTheMaximum) {
  DurationHistogram h(10'000'000);
  EXPECT_EQ(h.quantile_ns(0.5), 0);
  for (int i = 0; i < 100; ++i) {
    h.add(i * 1000 + 500);  // 0.5 us, 1.5 us, ... 99.5 us
  }
  EXPECT_EQ(h.count(), 100);
  EXPECT_EQ(h.quantile_ns(0.50), 50'000);  // the 50th sample, 49.5 us, is in bin [49, 50) us
  EXPECT_EQ(h.quantile_ns(0.99), 99'000);
  EXPECT_EQ(h.quantile_ns(1.0), 99'500);  // the top bin's edge is capped by the exact maximum
  EXPECT_EQ(h.max_ns(), 99'500);
}

TEST(DurationHistogram, OverflowQuantileIsTheMaximumAndNegativesCountAsZero) {
  DurationHistogram h(5'000);
  h.add(-7);
  h.add(1'000'000);
  h.add(2'000'000);
  EXPECT_EQ(h.quantile_ns(0.3), 1'000);  // the clamped negative sample, in bin [0, 1) us
  EXPECT_EQ(h.quantile_ns(0.5), 2'000'000);
  EXPECT_EQ(h.max_ns(), 2'000'000);
  h.clear();
  EXPECT_EQ(h.count(), 0);
  EXPECT_EQ(h.max_ns(), 0);
}

TEST(PaceStatistics, PerfectLoopHasNoMissesAndNoJitter) {
  PaceStatistics stats(kPeriod, kTolerance);
  stats.start(0);
  std::int64_t deadline = kPeriod;
  for (int k = 1; k <= 1000; ++k) {
    stats.latency(300'000);
    deadline = stats.period(deadline, deadline - 500'000, deadline);
  }
  EXPECT_EQ(deadline, 1001 * kPeriod);  // still on the grid: start + k * period
  const PaceFigures f = stats.figures();
  EXPECT_EQ(f.writes, 1001);
  EXPECT_EQ(f.periods, 1000);
  EXPECT_EQ(f.misses, 0);
  EXPECT_EQ(f.jitter_max_s, 0.0);
  EXPECT_DOUBLE_EQ(f.worst_latency_s, 300e-6);
  EXPECT_DOUBLE_EQ(f.elapsed_s, 1.0);
  EXPECT_DOUBLE_EQ(f.miss_fraction(), 0.0);
}

TEST(PaceStatistics, LateWakeShortensTheNextPeriodInsteadOfDrifting) {
  PaceStatistics stats(kPeriod, kTolerance);
  stats.start(0);
  // Period 1 wakes 300 us late (a miss); period 2 is on time again.
  std::int64_t deadline = stats.period(kPeriod, 500'000, kPeriod + 300'000);
  EXPECT_EQ(deadline, 2 * kPeriod);
  deadline = stats.period(deadline, deadline - 100'000, deadline);
  EXPECT_EQ(deadline, 3 * kPeriod);
  const PaceFigures f = stats.figures();
  EXPECT_EQ(f.misses, 1);
  EXPECT_EQ(f.periods, 2);
  EXPECT_DOUBLE_EQ(f.miss_fraction(), 0.5);
  // Periods of 1.3 ms and 0.7 ms: 300 us of jitter each.
  EXPECT_NEAR(f.jitter_max_s, 300e-6, 1e-12);
  EXPECT_NEAR(f.jitter_p50_s, 300e-6, 1e-12);
}

TEST(PaceStatistics, OverrunSkipsWholePeriodsAndCountsThemAsMisses) {
  PaceStatistics stats(kPeriod, kTolerance);
  stats.start(0);
  // The work of period 1 took 3.4 ms: called (and sent) at 4.4 ms, deadlines 1..4 ms missed.
  const std::int64_t deadline = stats.period(kPeriod, 4'400'000, 4'400'000);
  EXPECT_EQ(deadline, 5 * kPeriod);  // the next deadline stays on the grid
  const PaceFigures f = stats.figures();
  EXPECT_EQ(f.periods, 4);
  EXPECT_EQ(f.misses, 4);
  EXPECT_EQ(f.writes, 2);
  EXPECT_NEAR(f.jitter_max_s, 3.4e-3, 1e-12);
}

TEST(PaceStatistics, MissesWhileBrakedAreCountedApartAndNotInTheFraction) {
  PaceStatistics stats(kPeriod, kTolerance);
  stats.start(0);
  // A 2.5 ms stall with every joint braked (a batch fit), then one late wake-up while moving.
  std::int64_t deadline = stats.period(kPeriod, 3'500'000, 3'500'000, true);
  EXPECT_EQ(deadline, 4 * kPeriod);
  deadline = stats.period(deadline, deadline - 100'000, deadline + 300'000, false);
  const PaceFigures f = stats.figures();
  EXPECT_EQ(f.braked_misses, 3);  // the late write and the two periods it skipped
  EXPECT_EQ(f.misses, 1);
  EXPECT_EQ(f.periods, 4);
  EXPECT_DOUBLE_EQ(f.miss_fraction(), 0.25);
}

TEST(PaceStatistics, PercentilesAreOrderedOverAMixedSample) {
  PaceStatistics stats(kPeriod, kTolerance);
  stats.start(0);
  std::int64_t deadline = kPeriod;
  // Wake-up lateness cycling 0..99 us, with a 2 ms hiccup every 250 periods.
  for (int k = 1; k <= 5000; ++k) {
    const std::int64_t late = (k % 250 == 0) ? 2'000'000 : (k % 100) * 1000;
    deadline = stats.period(deadline, deadline - 10'000, deadline + late);
  }
  const PaceFigures f = stats.figures();
  EXPECT_LE(f.jitter_p50_s, f.jitter_p99_s);
  EXPECT_LE(f.jitter_p99_s, f.jitter_max_s);
  EXPECT_GT(f.jitter_p50_s, 0.0);
  // Into a hiccup (2 ms late) from a period 49 us late: 3 ms - 49 us, nominal 1 ms.
  EXPECT_NEAR(f.jitter_max_s, 2e-3 - 49e-6, 1e-9);
  // Each hiccup misses its deadline and skips the two periods it overslept.
  EXPECT_EQ(f.misses, 20 * 3);
  EXPECT_EQ(f.periods, 5000 + 20 * 2);
}

TEST(PaceStatistics, RejectsANonPositivePeriod) {
  EXPECT_THROW(PaceStatistics(0, 0), std::invalid_argument);
  EXPECT_THROW(PaceStatistics(kPeriod, -1), std::invalid_argument);
}

}  // namespace
}  // namespace gravitas::daemon::pace
