// The monitor: self-test failures, drift, isolation and staleness, on synthetic result streams.
#include "diagnostics/monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "diagnostics/measured_models.hpp"
#include "synthetic_results.hpp"

namespace gravitas::diagnostics {
namespace {

using estimator::CalibrationResult;
using estimator::JointResult;
using estimator::JointStatus;
using plant::FaultKind;

using synthetic::cycle;
using synthetic::healthy_joint;

TEST(Monitor, SelfTestFailureIsAnImmediateError) {
  const DiagnosticsModel model = make_diagnostics_model("test", 2);
  DiagnosticsData data;
  std::mt19937_64 rng(1);
  CalibrationResult r = cycle(rng);
  r.joints[1].status = JointStatus::kNotConverged;
  r.joints[1].cause = estimator::FailureCause::kSensorStuck;
  const DeviceHealth h = assess(model, data, "hc-1", r);
  EXPECT_EQ(h.level, Level::kError);
  EXPECT_EQ(h.joints[1].level, Level::kError);
  ASSERT_FALSE(h.joints[1].hypotheses.empty());
  EXPECT_EQ(h.joints[1].hypotheses.front().kind, FaultKind::kSensorStuck)
      << plant::to_string(h.joints[1].hypotheses.front().kind);
  EXPECT_EQ(h.joints[0].level, Level::kOk);
}

// Hypotheses come from the typed cause, never from the wording of the reason: the same words
// with another cause give that cause's hypotheses.
TEST(Monitor, SelfTestHypothesesFollowTheCauseNotTheReason) {
  const DiagnosticsModel model = make_diagnostics_model("test", 2);
  const struct {
    estimator::FailureCause cause;
    FaultKind first;
  } cases[] = {
      {estimator::FailureCause::kSensorStuck, FaultKind::kSensorStuck},
      {estimator::FailureCause::kTendonAntagonism, FaultKind::kTendonBreak},
      {estimator::FailureCause::kEndStop, FaultKind::kTendonBreak},
      {estimator::FailureCause::kTrackingDiverged, FaultKind::kMotorTorque},
      {estimator::FailureCause::kEstimateDiverged, FaultKind::kMotorTorque},
      {estimator::FailureCause::kInvalidSamples, FaultKind::kTendonStiffness},
      {estimator::FailureCause::kNotSettled, FaultKind::kTendonBreak},
  };
  for (const auto& c : cases) {
    DiagnosticsData data;
    std::mt19937_64 rng(3);
    CalibrationResult r = cycle(rng);
    r.joints[0].status = JointStatus::kNotConverged;
    r.joints[0].cause = c.cause;
    r.joints[0].reason = "the position sensor is stuck";  // misleading on purpose
    const DeviceHealth h = assess(model, data, "hc-1", r);
    ASSERT_FALSE(h.joints[0].hypotheses.empty());
    EXPECT_EQ(h.joints[0].hypotheses.front().kind, c.first)
        << estimator::to_string(c.cause) << ": "
        << plant::to_string(h.joints[0].hypotheses.front().kind);
  }
}

// After a repair the old baseline describes another unit: a re-baselined joint learns the new
// values as its own instead of alarming on them; the other joint keeps its baseline.
TEST(Monitor, RebaselineStartsANewBaselineForThatJointOnly) {
  const DiagnosticsModel model = make_diagnostics_model("two-link", 2);
  ASSERT_FALSE(model.prior.empty()) << "two-link ships measured spreads";
  DiagnosticsData data;
  std::mt19937_64 rng(4);
  for (int c = 0; c < 5; ++c) (void)assess(model, data, "hc-1", cycle(rng));
  rebaseline(data, 2);
  EXPECT_EQ(data.joints[1].streams[0].samples, 0);
  EXPECT_GT(data.joints[0].streams[0].samples, 0);
  CalibrationResult moved = cycle(rng);
  moved.joints[1].gain_deg_per_v += 1.0;  // thousands of sigma: a new sensor
  for (int c = 0; c < 3; ++c) {
    moved.joints[0] = cycle(rng).joints[0];
    EXPECT_EQ(assess(model, data, "hc-1", moved).joints[1].level, Level::kOk) << c;
  }
  rebaseline(data, 0);
  EXPECT_EQ(data.joints[0].streams[0].samples, 0);
}

TEST(Monitor, UnobservableJointIsNotAFault) {
  const DiagnosticsModel model = make_diagnostics_model("test", 2);
  DiagnosticsData data;
  std::mt19937_64 rng(2);
  CalibrationResult r = cycle(rng);
  r.joints[0].status = JointStatus::kUnobservable;
  r.joints[0].reason = "axis parallel to gravity";
  const DeviceHealth h = assess(model, data, "hc-1", r);
  EXPECT_EQ(h.joints[0].level, Level::kOk);
  EXPECT_NE(h.joints[0].message.find("unobservable"), std::string::npos);
}

// A step in one parameter after the baseline: flagged within two cycles and isolated to the
// kind whose signature moves that parameter, on the right joint.
TEST(Monitor, DriftIsDetectedAndIsolated) {
  struct Case {
    FaultKind kind;
    void (*apply)(JointResult&);
  };
  const Case cases[] = {
      {FaultKind::kSensorGain, [](JointResult& j) { j.gain_deg_per_v *= 1.01; }},
      {FaultKind::kSensorOffset, [](JointResult& j) { j.offset_deg += 0.2; }},
      {FaultKind::kMotorTorque,
       [](JointResult& j) {
         j.gravity_moment_n_m *= 1.05;
         j.inertia_kg_m2 *= 1.05;
         j.coulomb_friction_n_m *= 1.05;
       }},
      {FaultKind::kTendonFriction, [](JointResult& j) { j.coulomb_friction_n_m *= 1.3; }},
  };
  for (const Case& c : cases) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      SCOPED_TRACE(std::string(plant::to_string(c.kind)) + " seed " + std::to_string(seed));
      const DiagnosticsModel model = make_diagnostics_model("test", 2);
      DiagnosticsData data;
      std::mt19937_64 rng(seed);
      for (int k = 0; k < 20; ++k) {
        ASSERT_EQ(assess(model, data, "hc", cycle(rng)).level, Level::kOk) << "cycle " << k;
      }
      DeviceHealth h;
      for (int k = 0; k < 2 && h.level == Level::kOk; ++k) {
        CalibrationResult r = cycle(rng);
        c.apply(r.joints[1]);
        h = assess(model, data, "hc", r);
      }
      ASSERT_NE(h.joints[1].level, Level::kOk);
      ASSERT_FALSE(h.joints[1].hypotheses.empty());
      EXPECT_EQ(h.joints[1].hypotheses.front().kind, c.kind)
          << plant::to_string(h.joints[1].hypotheses.front().kind);
      EXPECT_EQ(h.joints[1].hypotheses.front().joint, 2);
      EXPECT_EQ(h.joints[0].level, Level::kOk);
    }
  }
}

// The measured models carry one signature per (kind, joint, magnitude): a hypothesis is a
// (kind, joint), once, with the confidence of all its magnitudes together.
TEST(Monitor, HypothesesAreOnePerKindAndJointWithTheirMagnitudesConfidence) {
  const DiagnosticsModel model = make_diagnostics_model("two-link", 2);
  std::set<std::pair<FaultKind, int>> kinds;
  for (const Signature& sig : model.signatures) kinds.insert({sig.kind, sig.joint});
  ASSERT_LT(kinds.size(), model.signatures.size()) << "no kind has several magnitudes";
  const MeasuredModel* measured = measured_model("two-link", 2);
  ASSERT_NE(measured, nullptr);
  // Healthy two-link cycles at the measured cycle-to-cycle spread of each feature.
  const auto two_link_cycle = [&](std::mt19937_64& rng) {
    CalibrationResult r = cycle(rng);
    std::normal_distribution<double> n(0.0, 1.0);
    for (std::size_t j = 0; j < 2; ++j) {
      const auto sd = [&](Feature f) {
        return measured->spread[j * kFeatureCount + static_cast<std::size_t>(f)];
      };
      JointResult& jr = r.joints[j];
      jr.gain_deg_per_v = -7.6 + sd(Feature::kGain) * n(rng);
      jr.offset_deg = 10.0 + sd(Feature::kOffset) * n(rng);
      jr.gravity_moment_n_m = 0.6 + sd(Feature::kGravityMoment) * n(rng);
      jr.inertia_kg_m2 = 0.015 + sd(Feature::kInertia) * n(rng);
      jr.coulomb_friction_n_m = 0.05 + sd(Feature::kCoulomb) * n(rng);
      jr.viscous_friction_n_m_s_per_rad = 0.004 + sd(Feature::kViscous) * n(rng);
      jr.torque_residual_rms_n_m = 0.01 * std::exp(sd(Feature::kLogResidual) * n(rng));
      jr.converged_after_s = 8.0 + sd(Feature::kConvergenceTime) * n(rng);
      jr.reversal_distortion = 0.1 * std::exp(sd(Feature::kReversalDistortion) * n(rng));
    }
    return r;
  };
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    DiagnosticsData data;
    std::mt19937_64 rng(seed);
    for (int k = 0; k < 20; ++k) (void)assess(model, data, "hc", two_link_cycle(rng));
    CalibrationResult r = two_link_cycle(rng);
    r.joints[1].gain_deg_per_v *= 1.01;
    const DeviceHealth h = assess(model, data, "hc", r);
    ASSERT_NE(h.joints[1].level, Level::kOk);
    const auto& hyps = h.joints[1].hypotheses;
    ASSERT_FALSE(hyps.empty());
    std::set<std::pair<FaultKind, int>> seen;
    double sum = 0.0;
    for (const FaultHypothesis& hyp : hyps) {
      EXPECT_TRUE(seen.insert({hyp.kind, hyp.joint}).second)
          << plant::to_string(hyp.kind) << " " << hyp.joint;
      sum += hyp.confidence;
    }
    EXPECT_LE(sum, 1.0 + 1e-12);
    EXPECT_EQ(hyps.front().kind, FaultKind::kSensorGain) << plant::to_string(hyps.front().kind);
    EXPECT_EQ(hyps.front().joint, 2);
  }
}

TEST(Monitor, TrendPredictsCyclesToLimit) {
  const DiagnosticsModel model = make_diagnostics_model("test", 1);
  DiagnosticsData data;
  std::mt19937_64 rng(5);
  DeviceHealth h;
  for (int k = 0; k < 34; ++k) {
    CalibrationResult r = cycle(rng, 1);
    if (k >= 24) r.joints[0].offset_deg += 0.004 * (k - 23);  // 0.4 sigma per cycle
    h = assess(model, data, "hc", r);
  }
  ASSERT_TRUE(h.joints[0].trend.has_value());
  EXPECT_EQ(h.joints[0].trend->parameter, "offset_deg");
  EXPECT_GT(h.joints[0].trend->slope_per_cycle, 0.0);
}

TEST(Monitor, SilentDeviceGoesStale) {
  DiagnosticsModel model = make_diagnostics_model("test", 2);
  model.stale_after_s = 60.0;
  DiagnosticsData data;
  std::mt19937_64 rng(3);
  const DeviceHealth h = assess(model, data, "hc", cycle(rng));
  EXPECT_EQ(with_age(model, h, 10.0).level, Level::kOk);
  EXPECT_EQ(with_age(model, h, 61.0).level, Level::kStale);
  EXPECT_EQ(to_string(Level::kStale), "STALE");
  EXPECT_EQ(level_from_string("WARN"), Level::kWarn);
}

}  // namespace
}  // namespace gravitas::diagnostics

namespace gravitas::diagnostics {
namespace {

// The friction feature is Coulomb plus viscous at the model's friction speed, and the Coulomb
// level alone where no speed is known; the two-link model ships a speed for each joint.
TEST(Features, FrictionFeatureWeighsViscousByTheModelsSpeed) {
  estimator::JointResult j;
  j.coulomb_friction_n_m = 0.05;
  j.viscous_friction_n_m_s_per_rad = 0.02;
  const auto friction = static_cast<std::size_t>(Feature::kCoulomb);
  EXPECT_DOUBLE_EQ(extract_features(j).value[friction], 0.05);
  EXPECT_DOUBLE_EQ(extract_features(j, 0.9).value[friction], 0.05 + 0.9 * 0.02);
  const DiagnosticsModel m = make_diagnostics_model("two-link", 2);
  ASSERT_EQ(m.friction_speed_rad_per_s.size(), 2U);
  for (const double w : m.friction_speed_rad_per_s) EXPECT_GT(w, 0.1);
}

}  // namespace
}  // namespace gravitas::diagnostics
