// The change detector's false-alarm rate and detection delay, by simulation over seeded streams.
#include "diagnostics/change_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace gravitas::diagnostics {
namespace {

struct RunOutcome {
  int first_alarm_cycle = -1;  ///< cycle index (after the baseline) of the first WARN or ALARM
};

RunOutcome run_stream(const ChangeDetectorModel& model, std::uint64_t seed, int cycles, int onset,
                      double step_sigma, double ramp_sigma_per_cycle) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double mean = 3.0, sigma = 0.01;
  ChangeDetectorData data;
  RunOutcome out;
  for (int c = 0; c < model.baseline_cycles + cycles; ++c) {
    const int k = c - model.baseline_cycles;  // cycle after the baseline
    double shift = 0.0;
    if (k >= onset) shift = step_sigma + ramp_sigma_per_cycle * (k - onset + 1);
    const ChangeState s = update(model, data, mean + sigma * (noise(rng) + shift), sigma * 0.2);
    if (k >= 0 && out.first_alarm_cycle < 0 &&
        (s == ChangeState::kWarn || s == ChangeState::kAlarm)) {
      out.first_alarm_cycle = k;
    }
  }
  return out;
}

TEST(ChangeDetector, HealthyStreamsRarelyAlarm) {
  const ChangeDetectorModel model;
  int alarms = 0;
  const int seeds = 400, cycles = 500;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    if (run_stream(model, seed, cycles, cycles + 1, 0.0, 0.0).first_alarm_cycle >= 0) ++alarms;
  }
  const double per_stream_cycle = static_cast<double>(alarms) / (seeds * cycles);
  // Nine watched streams per joint must stay within 1 alarm per 1,000 joint-cycles.
  EXPECT_LT(per_stream_cycle * 9.0, 1e-3) << alarms << " streams of " << seeds << " alarmed";
}

TEST(ChangeDetector, SixSigmaStepDetectedWithinTwoCycles) {
  const ChangeDetectorModel model;
  int late = 0;
  const int seeds = 400;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const RunOutcome o = run_stream(model, seed, 40, 20, 6.0, 0.0);
    if (o.first_alarm_cycle < 20 || o.first_alarm_cycle > 21) ++late;
  }
  EXPECT_LE(late, seeds / 20) << late << " of " << seeds << " missed the 2-cycle window";
}

// A ramp of 0.25 sigma per cycle crosses the 6 sigma minimum detectable step 24 cycles after
// onset; it must be flagged within 3 cycles of that, and not before the onset.
TEST(ChangeDetector, RampCaughtWithinThreeCyclesOfTheMinimum) {
  const ChangeDetectorModel model;
  int missed = 0;
  const int seeds = 400, onset = 10;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const RunOutcome o = run_stream(model, seed, 60, onset, 0.0, 0.25);
    if (o.first_alarm_cycle < onset || o.first_alarm_cycle > onset + 24 + 3) ++missed;
  }
  EXPECT_LE(missed, seeds / 20) << missed << " of " << seeds;
}

TEST(ChangeDetector, AlarmClearsAfterQuietCycles) {
  ChangeDetectorModel model;
  ChangeDetectorData d;
  for (int c = 0; c < model.baseline_cycles; ++c) update(model, d, (c % 2 ? 1.0 : -1.0), 0.0);
  EXPECT_EQ(update(model, d, 100.0, 0.0), ChangeState::kAlarm);
  EXPECT_EQ(d.rule, "jump");
  for (int c = 0; c < model.clear_cycles - 1; ++c) {
    EXPECT_EQ(update(model, d, 0.0, 0.0), ChangeState::kAlarm);
  }
  EXPECT_EQ(update(model, d, 0.0, 0.0), ChangeState::kInControl);
}

TEST(ChangeDetector, NanIsIgnored) {
  const ChangeDetectorModel model;
  ChangeDetectorData d;
  for (int c = 0; c < model.baseline_cycles; ++c) update(model, d, 1.0 + 0.01 * c, 0.0);
  const ChangeDetectorData before = d;
  EXPECT_EQ(update(model, d, std::numeric_limits<double>::quiet_NaN(), 0.0), before.state);
  EXPECT_EQ(d.cusum_up, before.cusum_up);
}

// Self-starting mode: the spread is known (the model's prior scale), only the mean is learned,
// and detection runs from the second observation on recursive residuals.
struct SelfStartingRun {
  int first_alarm = -1;  ///< 0-based cycle of the first WARN or ALARM
  double mean_at_end = 0.0;
};

/// A unit's stream against the prior scale 0.02 with `prior_dof` degrees of freedom. With
/// `unit_dof` finite the unit's own spread is drawn from the scaled-inverse-chi-squared
/// distribution about 0.02 with that many degrees of freedom (units differ); steps and ramps are
/// in units of the unit's own spread.
SelfStartingRun run_self_starting(std::uint64_t seed, int cycles, int onset, double step_sigma,
                                  double ramp_sigma_per_cycle,
                                  double prior_dof = std::numeric_limits<double>::infinity(),
                                  double unit_dof = std::numeric_limits<double>::infinity()) {
  const ChangeDetectorModel model;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double mean = -4.0, prior_sigma = 0.02;
  double sigma = prior_sigma;
  if (std::isfinite(unit_dof)) {
    std::chi_squared_distribution<double> chi2(unit_dof);
    sigma = prior_sigma * std::sqrt(unit_dof / chi2(rng));
  }
  ChangeDetectorData data;
  SelfStartingRun out;
  for (int c = 0; c < cycles; ++c) {
    double shift = 0.0;
    if (c >= onset) shift = step_sigma + ramp_sigma_per_cycle * (c - onset + 1);
    const ChangeState s = update(model, data, mean + sigma * (noise(rng) + shift), NAN,
                                 PriorScale{prior_sigma, prior_dof});
    if (out.first_alarm < 0 && (s == ChangeState::kWarn || s == ChangeState::kAlarm)) {
      out.first_alarm = c;
    }
  }
  out.mean_at_end = (data.mean - mean) / sigma;
  return out;
}

int healthy_alarms(int seeds, int cycles, double prior_dof, double unit_dof) {
  int alarms = 0;
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(seeds); ++seed) {
    if (run_self_starting(seed, cycles, cycles + 1, 0.0, 0.0, prior_dof, unit_dof).first_alarm >=
        0) {
      ++alarms;
    }
  }
  return alarms;
}

// Counted from the first cycle: alarm episodes of eight watched streams stay under 0.5 per 1,000
// joint-cycles (each stream once: the first alarm of a run).
TEST(ChangeDetector, SelfStartingHealthyStreamsRarelyAlarmFromTheFirstCycle) {
  int alarms = 0;
  const int seeds = 2000, cycles = 200;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    if (run_self_starting(seed, cycles, cycles + 1, 0.0, 0.0).first_alarm >= 0) ++alarms;
  }
  const double per_stream_cycle = static_cast<double>(alarms) / (seeds * cycles);
  EXPECT_LT(per_stream_cycle * 8.0, 0.5e-3) << alarms << " streams of " << seeds << " alarmed";
}

// Units whose own spreads scatter about the model's (scaled-inverse-chi-squared, 8 degrees of
// freedom: a unit's sigma within about 0.6-1.6x of the model's): judged with the prior's degrees
// of freedom, the false-alarm rate counted from the first cycle stays within the budget; taking
// every unit to have the model's spread (what the detector did before it knew the degrees of
// freedom) alarms several times as often.
TEST(ChangeDetector, SelfStartingUnitsWithTheirOwnSpreadRarelyAlarm) {
  const int seeds = 2000, cycles = 30;
  const int with_dof = healthy_alarms(seeds, cycles, 8.0, 8.0);
  const int without = healthy_alarms(seeds, cycles, std::numeric_limits<double>::infinity(), 8.0);
  EXPECT_LT(with_dof * 8.0 / (seeds * cycles), 0.5e-3) << with_dof << " of " << seeds;
  EXPECT_GT(without, 4 * std::max(with_dof, 1)) << without << " against " << with_dof;
}

// The price of not knowing a unit's spread: with 8 degrees of freedom (units' spreads within
// about 0.6-1.6x of the model's) a step from the third cycle on must be larger to be flagged
// within two cycles of its onset: 8 sigma in at least 80 % of streams, 12 sigma in 95 % (with the
// scale known, 6 sigma in 95 %: SelfStartingStepDetectedFromTheThirdCycle).
TEST(ChangeDetector, SelfStartingStepDetectedWithAnUncertainScale) {
  for (const double step : {8.0, 12.0}) {
    int late = 0;
    const int seeds = 1000;
    for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
      const int onset = 2 + static_cast<int>(seed % 28);
      const SelfStartingRun r = run_self_starting(seed, onset + 10, onset, step, 0.0, 8.0, 8.0);
      if (r.first_alarm < onset || r.first_alarm > onset + 1) ++late;
    }
    EXPECT_LE(late, step < 10.0 ? seeds / 5 : seeds / 20)
        << "step " << step << ": " << late << " of " << seeds << " outside the 2-cycle window";
  }
}

// A step anywhere from the third cycle on, even inside what used to be a blind 20-cycle
// baseline, is flagged within two cycles in at least 95 % of streams (onsets spread over 2..29).
TEST(ChangeDetector, SelfStartingStepDetectedFromTheThirdCycle) {
  int late = 0, early = 0;
  const int seeds = 1000;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const int onset = 2 + static_cast<int>(seed % 28);
    const SelfStartingRun r = run_self_starting(seed, onset + 10, onset, 6.0, 0.0);
    if (r.first_alarm >= 0 && r.first_alarm < onset) ++early;
    if (r.first_alarm < onset || r.first_alarm > onset + 1) ++late;
  }
  EXPECT_LE(late, seeds / 20) << late << " of " << seeds << " outside the 2-cycle window";
  EXPECT_LE(early, seeds / 100) << early << " alarmed before the onset";
}

// A change inside the learning window ends it: the baseline stays the segment before the change
// and the alarm stands while the fault does.
TEST(ChangeDetector, SelfStartingBaselineDoesNotAbsorbAChange) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const SelfStartingRun r = run_self_starting(seed, 40, 4, 10.0, 0.0);
    EXPECT_GE(r.first_alarm, 4) << "seed " << seed;
    EXPECT_LE(r.first_alarm, 5) << "seed " << seed;
    EXPECT_LT(std::abs(r.mean_at_end), 2.0) << "seed " << seed << ": baseline absorbed the step";
  }
}

TEST(ChangeDetector, SelfStartingRampCaughtWithinThreeCyclesOfTheMinimum) {
  int missed = 0;
  const int seeds = 400;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const int onset = 2 + static_cast<int>(seed % 20);
    // 0.5 sigma per cycle crosses 6 sigma 12 cycles after the onset.
    const SelfStartingRun r = run_self_starting(seed, onset + 30, onset, 0.0, 0.5);
    if (r.first_alarm < onset || r.first_alarm > onset + 12 + 3) ++missed;
  }
  EXPECT_LE(missed, seeds / 20) << missed << " of " << seeds;
}

}  // namespace
}  // namespace gravitas::diagnostics
