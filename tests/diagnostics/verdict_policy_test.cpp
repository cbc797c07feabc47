// The one verdict policy: a self-test failure, an unobservable joint, the cycle's own limits and
// drift, each with its typed basis, and which speaks when two of them say something.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "diagnostics/cycle_limits.hpp"
#include "diagnostics/health.hpp"
#include "diagnostics/monitor.hpp"
#include "synthetic_results.hpp"

namespace gravitas::diagnostics {
namespace {

using estimator::CalibrationResult;
using estimator::JointResult;
using estimator::JointStatus;

using synthetic::cycle;
using synthetic::healthy_joint;

TEST(CycleLimits, EachLimitInItsOrderWithTheFigurePastIt) {
  const CycleLimits limits;
  std::mt19937_64 rng(11);
  const JointResult good = healthy_joint(1, rng);
  EXPECT_EQ(check_cycle_limits(limits, good).level, Level::kOk);
  EXPECT_TRUE(check_cycle_limits(limits, good).evidence.empty());

  const struct {
    void (*apply)(JointResult&);
    Level level;
    const char* statistic;
    const char* words;
  } cases[] = {
      {[](JointResult& j) { j.max_current_fraction = 1.2; }, Level::kWarn, "max_current_fraction",
       "peak current at 120 %"},
      {[](JointResult& j) {
         j.gain_ci95_deg_per_v = {-7.7, -7.5};
       },
       Level::kWarn, "gain_ci95_halfwidth_percent", "gain uncertain"},
      {[](JointResult& j) {
         j.offset_ci95_deg = {9.0, 11.0};
       },
       Level::kWarn, "offset_ci95_halfwidth_deg", "offset uncertain: +/-1.000 deg"},
      {[](JointResult& j) { j.offset_deg = std::numeric_limits<double>::quiet_NaN(); },
       Level::kError, "finite_estimates", "not usable"},
      // Several at once: the first in order speaks.
      {[](JointResult& j) {
         j.max_current_fraction = 1.5;
         j.offset_ci95_deg = {9.0, 11.0};
       },
       Level::kWarn, "max_current_fraction", "peak current"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.statistic);
    JointResult joint = good;
    c.apply(joint);
    const CycleFinding finding = check_cycle_limits(limits, joint);
    EXPECT_EQ(finding.level, c.level);
    EXPECT_NE(finding.message.find(c.words), std::string::npos) << finding.message;
    ASSERT_EQ(finding.evidence.size(), 1U);
    EXPECT_EQ(finding.evidence[0].statistic, c.statistic);
  }
}

TEST(VerdictPolicy, EveryJointSaysWhatItsVerdictRestsOn) {
  const DiagnosticsModel model = make_diagnostics_model("test", 2);
  DiagnosticsData data;
  std::mt19937_64 rng(5);
  CalibrationResult r = cycle(rng);
  EXPECT_EQ(assess(model, data, "hc", r).joints[0].basis, Basis::kNominal);
  r = cycle(rng);
  r.joints[0].status = JointStatus::kUnobservable;
  r.joints[0].reason = "axis parallel to gravity";
  r.joints[1].status = JointStatus::kDiverged;
  r.joints[1].cause = estimator::FailureCause::kTrackingDiverged;
  const DeviceHealth h = assess(model, data, "hc", r);
  EXPECT_EQ(h.joints[0].level, Level::kOk);
  EXPECT_EQ(h.joints[0].basis, Basis::kUnobservable);
  EXPECT_EQ(h.joints[1].level, Level::kError);
  EXPECT_EQ(h.joints[1].basis, Basis::kSelfTest);
  EXPECT_EQ(h.level, Level::kError);
  EXPECT_EQ(h.message, "1 joint(s) ERROR");
}

TEST(VerdictPolicy, ACycleLimitSpeaksWhenDriftSaysLess) {
  DiagnosticsModel model = make_diagnostics_model("test", 2);
  DiagnosticsData data;
  std::mt19937_64 rng(7);
  CalibrationResult r = cycle(rng);
  r.joints[1].offset_ci95_deg = {r.joints[1].offset_deg - 1.0, r.joints[1].offset_deg + 1.0};
  DeviceHealth h = assess(model, data, "hc", r);
  EXPECT_EQ(h.joints[1].level, Level::kWarn);
  EXPECT_EQ(h.joints[1].basis, Basis::kCycleLimit);
  EXPECT_NE(h.joints[1].message.find("offset uncertain"), std::string::npos);
  EXPECT_EQ(h.joints[0].level, Level::kOk);
  // The limits come from the model: raised, the same cycle is OK.
  model.limits.offset_ci95_halfwidth_warn_deg = 2.0;
  DiagnosticsData fresh;
  h = assess(model, fresh, "hc", r);
  EXPECT_EQ(h.joints[1].level, Level::kOk);
  EXPECT_EQ(h.joints[1].basis, Basis::kNominal);
}

// Drift that says as much or more keeps its message (it explains more); the limit's figure is
// still in the evidence.
TEST(VerdictPolicy, DriftOutranksACycleLimitOfTheSameLevel) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const DiagnosticsModel model = make_diagnostics_model("test", 2);
    DiagnosticsData data;
    std::mt19937_64 rng(seed);
    for (int k = 0; k < 20; ++k) ASSERT_EQ(assess(model, data, "hc", cycle(rng)).level, Level::kOk);
    DeviceHealth h;
    for (int k = 0; k < 2 && h.joints.empty(); ++k) {
      CalibrationResult r = cycle(rng);
      r.joints[1].gain_deg_per_v *= 1.01;
      r.joints[1].max_current_fraction = 1.1;
      h = assess(model, data, "hc", r);
      if (h.joints[1].basis != Basis::kDrift) h = {};
    }
    ASSERT_FALSE(h.joints.empty()) << "no drift verdict within two cycles";
    EXPECT_GE(h.joints[1].level, Level::kWarn);
    EXPECT_EQ(h.joints[1].message.rfind("parameter drift", 0), 0U) << h.joints[1].message;
    bool limit_evidence = false;
    for (const Evidence& e : h.joints[1].evidence) {
      limit_evidence = limit_evidence || e.statistic == "max_current_fraction";
    }
    EXPECT_TRUE(limit_evidence);
  }
}

TEST(HealthMarks, StaleAndDeviceErrorKeepTheJointsAndSayWhy) {
  DeviceHealth h;
  h.device_id = "hc";
  h.joints.resize(2);
  h.joints[0].joint = 1;
  h.joints[1].joint = 2;
  h.joints[1].level = Level::kWarn;
  h.joints[1].hypotheses.push_back({plant::FaultKind::kSensorGain, 2, 0.7, {}});
  const DeviceHealth stale = mark_stale(h, "no completed cycle for 30s");
  EXPECT_EQ(stale.level, Level::kStale);
  for (const JointHealth& j : stale.joints) {
    EXPECT_EQ(j.level, Level::kStale);
    EXPECT_EQ(j.basis, Basis::kStale);
    EXPECT_EQ(j.message, "no completed cycle for 30s");
  }
  EXPECT_EQ(stale.joints[1].hypotheses.size(), 1U) << "the last known explanation is kept";

  const DeviceHealth failed = device_error(h, 2, "cycle 3 failed: boom");
  ASSERT_EQ(failed.joints.size(), 2U);
  EXPECT_EQ(failed.joints[0].basis, Basis::kDeviceError);
  EXPECT_EQ(failed.joints[1].level, Level::kError);
  EXPECT_EQ(device_error({}, 3, "x").joints.size(), 3U);
  const DeviceHealth whole = device_error({}, 0, "model did not load");
  ASSERT_EQ(whole.joints.size(), 1U);
  EXPECT_EQ(whole.joints[0].joint, 0);
}

TEST(HealthNames, OneTableForNamesAndWireValues) {
  for (const Level level : {Level::kOk, Level::kWarn, Level::kError, Level::kStale}) {
    EXPECT_EQ(level_from_string(to_string(level)), level);
    EXPECT_EQ(level_from_wire(static_cast<std::uint8_t>(level)), level);
  }
  EXPECT_FALSE(level_from_wire(4).has_value());
  EXPECT_FALSE(level_from_string("ok").has_value()) << "names are upper case";
  EXPECT_EQ(describe({{"a", 1.5, 2.0}, {"b", 3.0, 0.25}}),
            "a = 1.5 (threshold 2); b = 3 (threshold 0.25)");
}

}  // namespace
}  // namespace gravitas::diagnostics
