// The drift trend: baseline, slope, noise and the CUSUM onset, on seeded synthetic series and
// through the store.
#include "daemon/store/drift.hpp"

#include <gtest/gtest.h>

#include <random>

#include "daemon/store/history_writer.hpp"
#include "tests/store/history_fill.hpp"
#include "tests/store/temp_dir.hpp"

namespace gravitas::daemon::store {
namespace {

constexpr double kHour = 3600.0;
constexpr double kT0 = 1.7e9;

TEST(StoreDrift, ExactSlopeAndChangeOnALine) {
  DriftAccumulator accumulator("d", 1, DriftParameter::kGain, {.baseline_cycles = 5});
  for (int i = 0; i < 48; ++i) {
    accumulator.add(kT0 + kHour * i, 2.0 + 0.024 * i, 0.01, i + 1);
  }
  const auto trend = accumulator.finish();
  EXPECT_EQ(trend.count, 48);
  EXPECT_NEAR(trend.slope_per_day, 0.024 * 24, 1e-9);
  EXPECT_NEAR(trend.slope_stderr_per_day, 0.0, 1e-9);
  EXPECT_NEAR(trend.baseline, 2.0 + 0.024 * 2, 1e-12);
  EXPECT_NEAR(trend.latest, 2.0 + 0.024 * 47, 1e-12);
  EXPECT_EQ(trend.recent_count, 5);
  EXPECT_NEAR(trend.recent, 2.0 + 0.024 * 45, 1e-12);
  EXPECT_NEAR(trend.change, 0.024 * 43, 1e-12);
  EXPECT_EQ(trend.latest_cycle, 48);
  EXPECT_EQ(trend.baseline_until_unix_s, kT0 + 4 * kHour);
}

TEST(StoreDrift, NonFiniteValuesAreSkippedAndFewPointsAreHandled) {
  DriftAccumulator accumulator("d", 1, DriftParameter::kOffset, {});
  EXPECT_EQ(accumulator.finish().count, 0);
  EXPECT_FALSE(accumulator.finish().beyond_noise);
  accumulator.add(kT0, estimator::kNotAvailable, 0.1, 1);
  accumulator.add(kT0 + 1, 1.0, estimator::kNotAvailable, 2);
  const auto one = accumulator.finish();
  EXPECT_EQ(one.count, 1);
  EXPECT_EQ(one.baseline, 1.0);
  EXPECT_TRUE(std::isnan(one.slope_per_day));
  EXPECT_TRUE(std::isnan(one.noise));
  EXPECT_FALSE(one.beyond_noise);
  EXPECT_THROW(DriftAccumulator("d", 1, DriftParameter::kGain, {.baseline_cycles = 0}),
               std::invalid_argument);
}

TEST(StoreDrift, StableSeriesRarelyLookBeyondNoise) {
  // 300 seeded healthy histories of 200 cycles: the |z| > 3 test on the latest value should
  // fire for well under 5 % of them (about 0.7 % expected with a 20-cycle baseline).
  int beyond = 0;
  int drifting = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.01);
    DriftAccumulator accumulator("d", 2, DriftParameter::kGain, {});
    for (int i = 0; i < 200; ++i) {
      accumulator.add(kT0 + kHour * i, -7.6 + noise(rng), 0.02, i + 1);
    }
    const auto trend = accumulator.finish();
    beyond += trend.beyond_noise ? 1 : 0;
    drifting += trend.drifting ? 1 : 0;
  }
  EXPECT_LE(beyond, 15);
  EXPECT_LE(drifting, beyond);
}

TEST(StoreDrift, StepIsFlaggedWithItsOnset) {
  // A 5-sigma step at cycle 150 of 200, over 200 seeds: always beyond noise, confirmed as a drift
  // in at least 98 % of histories, the onset within 3 cycles of the step in at least 90 %.
  int drifting = 0;
  int onset_close = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.01);
    DriftAccumulator accumulator("d", 2, DriftParameter::kGain, {});
    for (int i = 0; i < 200; ++i) {
      const double shift = i >= 150 ? 0.05 : 0.0;
      accumulator.add(kT0 + kHour * i, -7.6 + shift + noise(rng), 0.02, i + 1);
    }
    const auto trend = accumulator.finish();
    EXPECT_TRUE(trend.beyond_noise) << "seed " << seed << " z " << trend.z;
    EXPECT_GT(trend.slope_per_day, 0.0) << "seed " << seed;
    if (trend.drifting) {
      ++drifting;
      if (std::abs(*trend.drift_onset_unix_s - (kT0 + kHour * 150)) <= 3 * kHour) {
        ++onset_close;
      }
    }
  }
  EXPECT_GE(drifting, 196);
  EXPECT_GE(onset_close, 180);
}

TEST(StoreDrift, StoreFindsTheDriftingJointOnly) {
  test::TempDir dir;
  auto store = HistoryWriter::open_writer(dir.file("h.db"));
  (void)test::fill_history(
      store, {.cycles = 400, .joints = 6, .seed = 5, .drift = test::GainDrift{2, 250, 0.002}});
  const auto trends = store.drift({});
  ASSERT_EQ(trends.size(), 6U * std::size(kAllDriftParameters));
  int false_flags = 0;
  for (const auto& trend : trends) {
    SCOPED_TRACE(std::to_string(trend.joint) + " " +
                 std::string(drift_parameter_name(trend.parameter)));
    if (trend.joint == 2 && trend.parameter == DriftParameter::kGain) {
      EXPECT_TRUE(trend.drifting);
      ASSERT_TRUE(trend.drift_onset_unix_s.has_value());
      EXPECT_GE(*trend.drift_onset_unix_s, 1.7e9 + 3600.0 * 245);
      EXPECT_LE(*trend.drift_onset_unix_s, 1.7e9 + 3600.0 * 280);
      EXPECT_NEAR(trend.slope_per_day, 0.0, 1.0);
      EXPECT_GT(trend.z, 10.0);
    } else {
      false_flags += trend.drifting ? 1 : 0;
    }
  }
  // 41 healthy series at a nominal false-alarm rate well below 1 % each.
  EXPECT_LE(false_flags, 1);
  const auto one = store.drift({.joint = 2, .parameters = {DriftParameter::kOffset}});
  ASSERT_EQ(one.size(), 1U);
  EXPECT_FALSE(one[0].beyond_noise);
  const auto windowed = store.drift(
      {.joint = 2, .parameters = {DriftParameter::kGain}, .since_unix_s = 1.7e9 + 3600.0 * 300});
  ASSERT_EQ(windowed.size(), 1U);
  EXPECT_LT(windowed[0].count, 100);
  EXPECT_TRUE(store.drift({.device_id = "nobody"}).empty());
}

TEST(StoreDrift, ParameterNamesRoundTrip) {
  for (const auto parameter : kAllDriftParameters) {
    EXPECT_EQ(parse_drift_parameter(drift_parameter_name(parameter)), parameter);
    EXPECT_EQ(parse_drift_parameter(drift_parameter_field(parameter)), parameter);
  }
  EXPECT_THROW((void)parse_drift_parameter("mass"), std::invalid_argument);
}

}  // namespace
}  // namespace gravitas::daemon::store
