// Every branch of the joint verdict on its own: a converged evidence record, then one fact
// changed per row, and the order in which causes win when several hold at once.
#include "estimator/joint_verdict.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

namespace gravitas::estimator {
namespace {

VerdictEvidence converged_joint() {
  VerdictEvidence e;
  e.samples = 20000;
  e.gain_phase_ok = true;
  e.gravity_moment_n_m = 0.5;
  e.max_torque_n_m = 2.0;
  e.gain_settled = true;
  e.offset_fit_ok = true;
  e.offset_identifiable = true;
  e.gain_deg_per_v = 30.0;
  e.gain_sd_deg_per_v = 0.01;
  e.torque_residual_rms_n_m = 0.01;
  e.adaptive_gain_available = true;
  e.adaptive_gain_deg_per_v = -30.3;  // the recovery's sign may differ; 1 % apart
  return e;
}

struct Row {
  const char* what;
  std::function<void(VerdictEvidence&)> change;
  JointStatus status;
  FailureCause cause;
};

TEST(JointVerdict, ConvergedEvidenceConverges) {
  const Verdict v = decide_verdict(converged_joint(), options_for(Method::kDefault));
  EXPECT_EQ(v.status, JointStatus::kConverged);
  EXPECT_EQ(v.cause, FailureCause::kNone);
  EXPECT_TRUE(v.reason.empty());
}

TEST(JointVerdict, EachFailedCheckGivesItsStatusAndCause) {
  const CalibrationOptions o = options_for(Method::kDefault);
  const std::vector<Row> rows = {
      {"hardware refused",
       [](VerdictEvidence& e) { e.hardware_refusal = "the device refused to unlock joint 1"; },
       JointStatus::kNotConverged, FailureCause::kHardwareRefused},
      {"stuck sensor",
       [](VerdictEvidence& e) {
         e.stuck = true;
         e.stuck_cause = FailureCause::kSensorStuck;
         e.stuck_reason = "stuck";
       },
       JointStatus::kNotConverged, FailureCause::kSensorStuck},
      {"end stop",
       [](VerdictEvidence& e) {
         e.stuck = true;
         e.stuck_cause = FailureCause::kEndStop;
         e.stuck_reason = "on the end stop";
       },
       JointStatus::kNotConverged, FailureCause::kEndStop},
      {"tendon", [](VerdictEvidence& e) { e.tendon_failure = "the -q tendon does not pull"; },
       JointStatus::kNotConverged, FailureCause::kTendonAntagonism},
      {"invalid samples just over the limit",
       [&](VerdictEvidence& e) {
         e.bad_samples = static_cast<long>(o.self_test.max_bad_sample_fraction * 20000) + 1;
       },
       JointStatus::kSaturated, FailureCause::kInvalidSamples},
      {"current saturated just over the limit",
       [&](VerdictEvidence& e) {
         e.current_saturated_samples =
             static_cast<long>(o.self_test.max_current_saturation_fraction * 20000) + 1;
       },
       JointStatus::kSaturated, FailureCause::kCurrentSaturated},
      {"gain phase diverged",
       [](VerdictEvidence& e) {
         e.gain_phase_ok = false;
         e.gain_phase_failure_status = JointStatus::kDiverged;
         e.gain_phase_failure_cause = FailureCause::kTrackingDiverged;
         e.gain_phase_failure = "the tracking error exceeded its limit";
       },
       JointStatus::kDiverged, FailureCause::kTrackingDiverged},
      {"gravity too small",
       [&](VerdictEvidence& e) {
         e.gravity_moment_n_m = 0.99 * o.self_test.min_gravity_fraction * 2.0;
       },
       JointStatus::kUnobservable, FailureCause::kGravityTooSmall},
      {"not settled", [](VerdictEvidence& e) { e.gain_settled = false; },
       JointStatus::kNotConverged, FailureCause::kNotSettled},
      {"offset fit failed", [](VerdictEvidence& e) { e.offset_fit_ok = false; },
       JointStatus::kNotConverged, FailureCause::kOffsetFitFailed},
      {"offset not identifiable", [](VerdictEvidence& e) { e.offset_identifiable = false; },
       JointStatus::kUnobservable, FailureCause::kOffsetNotIdentifiable},
      {"gain interval too wide",
       [&](VerdictEvidence& e) {
         e.gain_sd_deg_per_v = 1.01 * o.self_test.max_relative_gain_ci * e.gain_deg_per_v / 2.0;
       },
       JointStatus::kNotConverged, FailureCause::kGainIntervalTooWide},
      {"residual too large",
       [&](VerdictEvidence& e) {
         e.torque_residual_rms_n_m =
             1.01 * o.self_test.max_residual_fraction * e.gravity_moment_n_m;
       },
       JointStatus::kNotConverged, FailureCause::kResidualTooLarge},
      {"gains disagree",
       [&](VerdictEvidence& e) {
         e.adaptive_gain_deg_per_v =
             e.gain_deg_per_v * (1.0 + 1.01 * o.self_test.max_gain_disagreement);
       },
       JointStatus::kNotConverged, FailureCause::kGainsDisagree},
  };
  for (const Row& row : rows) {
    VerdictEvidence e = converged_joint();
    row.change(e);
    const Verdict v = decide_verdict(e, o);
    EXPECT_EQ(v.status, row.status) << row.what << ": " << v.reason;
    EXPECT_EQ(v.cause, row.cause) << row.what << ": " << v.reason;
    EXPECT_FALSE(v.reason.empty()) << row.what << ": a failed check needs a reason";
  }
}

TEST(JointVerdict, ChecksJustInsideTheirLimitsStillConverge) {
  const CalibrationOptions o = options_for(Method::kDefault);
  VerdictEvidence e = converged_joint();
  e.bad_samples = static_cast<long>(o.self_test.max_bad_sample_fraction * 20000);
  e.current_saturated_samples =
      static_cast<long>(o.self_test.max_current_saturation_fraction * 20000);
  e.gain_sd_deg_per_v = 0.99 * o.self_test.max_relative_gain_ci * e.gain_deg_per_v / 2.0;
  e.torque_residual_rms_n_m = 0.99 * o.self_test.max_residual_fraction * e.gravity_moment_n_m;
  e.adaptive_gain_deg_per_v = e.gain_deg_per_v * (1.0 - 0.99 * o.self_test.max_gain_disagreement);
  EXPECT_EQ(decide_verdict(e, o).status, JointStatus::kConverged) << decide_verdict(e, o).reason;
}

TEST(JointVerdict, TheMostSpecificCauseWins) {
  const CalibrationOptions o = options_for(Method::kDefault);
  VerdictEvidence e = converged_joint();
  // Everything wrong at once: a refusing device explains the rest, then a stuck sensor.
  e.hardware_refusal = "the device refused a command for joint 1";
  e.stuck = true;
  e.stuck_cause = FailureCause::kSensorStuck;
  e.tendon_failure = "x";
  e.bad_samples = e.samples;
  e.gain_phase_ok = false;
  e.offset_fit_ok = false;
  EXPECT_EQ(decide_verdict(e, o).cause, FailureCause::kHardwareRefused);
  e.hardware_refusal.clear();
  EXPECT_EQ(decide_verdict(e, o).cause, FailureCause::kSensorStuck);
  e.stuck = false;
  EXPECT_EQ(decide_verdict(e, o).cause, FailureCause::kTendonAntagonism);
  e.tendon_failure.clear();
  EXPECT_EQ(decide_verdict(e, o).cause, FailureCause::kInvalidSamples);
  e.bad_samples = 0;
  e.gain_phase_failure_cause = FailureCause::kGainPhaseIncomplete;
  EXPECT_EQ(decide_verdict(e, o).cause, FailureCause::kGainPhaseIncomplete);
}

TEST(JointVerdict, ThePaperMethodSkipsTheBatchChecks) {
  const CalibrationOptions o = options_for(Method::kPaper);
  ASSERT_FALSE(o.batch.refine);
  VerdictEvidence e = converged_joint();
  e.gain_sd_deg_per_v = e.gain_deg_per_v;              // a useless interval
  e.adaptive_gain_deg_per_v = 2.0 * e.gain_deg_per_v;  // and disagreeing gains
  EXPECT_EQ(decide_verdict(e, o).status, JointStatus::kConverged);
}

TEST(JointVerdict, ARepeatedGainPhaseConvergesWithANote) {
  VerdictEvidence e = converged_joint();
  e.gain_attempts = 2;
  const Verdict v = decide_verdict(e, options_for(Method::kDefault));
  EXPECT_EQ(v.status, JointStatus::kConverged);
  EXPECT_NE(v.reason.find("attempt 2"), std::string::npos) << v.reason;
}

}  // namespace
}  // namespace gravitas::estimator
