// A small sample of the sampled scenario library (the full one runs as `gravitas-harness sample
// --count 3000`, README): faults of every kind on both two-link joints with onsets spread over a
// unit's first cycles, each unit its own, scored against the acceptance rates; and the sampler's
// own contract (deterministic, onsets and magnitudes in range).
#include <gtest/gtest.h>

#include <cmath>

#include "daemon/harness/harness_report.hpp"
#include "daemon/harness/harness_run.hpp"
#include "daemon/harness/scenario_sampler.hpp"

namespace gravitas::daemon::harness {
namespace {

TEST(ScenarioSampler, IsDeterministicAndStaysInRange) {
  SamplerSettings s;
  s.count = 500;
  s.healthy_count = 3;
  s.seed = 5;
  const std::vector<Scenario> a = sample_scenarios(s, 2), b = sample_scenarios(s, 2);
  ASSERT_EQ(a.size(), 503U);
  int ramps = 0, early = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].seed, b[i].seed);
    if (a[i].faults.empty()) {
      EXPECT_EQ(a[i].cycles, s.healthy_cycles);
      continue;
    }
    const ScenarioFault& f = a[i].faults[0];
    EXPECT_EQ(f.magnitude, b[i].faults[0].magnitude);
    EXPECT_GE(f.onset_cycle, 0);
    EXPECT_LE(f.onset_cycle, s.max_onset_cycle);
    EXPECT_TRUE(f.joint == 1 || f.joint == 2);
    if (const auto minimum = documented_minimum(f.kind)) {
      EXPECT_GE(std::abs(f.magnitude), *minimum * (1 - 1e-12)) << a[i].file;
      EXPECT_LE(std::abs(f.magnitude), *minimum * s.max_factor * (1 + 1e-12)) << a[i].file;
      if (f.kind == plant::FaultKind::kTendonStiffness) {
        EXPECT_LT(f.magnitude, 1.0);
      }
    }
    if (f.profile == plant::FaultProfile::kRamp) ++ramps;
    if (f.onset_cycle < 2) ++early;
    // The run reaches the full magnitude and scores at least tail_cycles after it.
    EXPECT_GE(a[i].cycles, f.onset_cycle + f.ramp_cycles + 1 + s.tail_cycles);
  }
  EXPECT_GT(ramps, 70);
  EXPECT_GT(early, 10);
  s.joints = {3};
  EXPECT_THROW((void)sample_scenarios(s, 2), std::invalid_argument);
}

// Onsets from the third cycle: detected in time, on the right joint, without false alarms,
// although every unit differs and most faults start inside what a learned baseline would spend
// blind.
TEST(SampledLibrary, EarlyFaultsOnVariedUnitsAreDetectedInTime) {
  SamplerSettings s;
  s.count = 30;
  s.seed = 20261218;
  s.max_onset_cycle = 10;
  s.tail_cycles = 3;
  HarnessOptions options;
  options.calibration = estimator::options_for(estimator::Method::kDefault);
  options.jobs = 2;
  const nlohmann::json summary =
      report_json(run_scenarios(sample_scenarios(s, 2), options))["summary"];
  SCOPED_TRACE(summary.dump());
  EXPECT_GE(summary["at_or_above_minimum"].get<int>(), 20);
  EXPECT_GE(summary["acceptance_rate"].get<double>(), 0.95);
  EXPECT_GE(summary["joint_isolation_rate"].get<double>(), 0.95);
  EXPECT_GE(summary["kind_isolation_rate"].get<double>(), 0.85);
  EXPECT_LE(summary["false_alarms"].get<int>(), 1);
}

}  // namespace
}  // namespace gravitas::daemon::harness
