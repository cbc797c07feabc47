// Which calibrations go to their device: a completed, converged calibration whose own checks
// passed; not an interrupted or failed one, nor one whose self-test or cycle limits flagged a
// joint. A drift verdict does not hold a calibration back.

#include <gtest/gtest.h>

#include <cmath>

#include "daemon/calibration/acceptance.hpp"
#include "daemon/calibration/calibration_version.hpp"

namespace gravitas::daemon::calibration {
namespace {

estimator::CalibrationResult converged(int joints) {
  estimator::CalibrationResult result;
  result.status = "ok";
  for (int j = 1; j <= joints; ++j) {
    estimator::JointResult joint;
    joint.joint = j;
    joint.status = estimator::JointStatus::kConverged;
    joint.gain_deg_per_v = 50.0 + j;
    joint.offset_deg = 0.1 * j;
    joint.gain_ci95_deg_per_v = {joint.gain_deg_per_v - 0.01, joint.gain_deg_per_v + 0.01};
    joint.offset_ci95_deg = {joint.offset_deg - 0.01, joint.offset_deg + 0.01};
    joint.inertia_kg_m2 = 1.0;  // not a value the device is given
    result.joints.push_back(joint);
  }
  return result;
}

diagnostics::DeviceHealth verdict(int joints, diagnostics::Level level, diagnostics::Basis basis) {
  diagnostics::DeviceHealth health;
  for (int j = 1; j <= joints; ++j) {
    diagnostics::JointHealth joint;
    joint.joint = j;
    joint.level = j == joints ? level : diagnostics::Level::kOk;
    joint.basis = j == joints ? basis : diagnostics::Basis::kNominal;
    joint.message = "m";
    health.joints.push_back(joint);
  }
  return health;
}

TEST(VersionAcceptance, AConvergedCalibrationThatPassedItsChecksIsGiven) {
  EXPECT_EQ(
      refusal(converged(2), verdict(2, diagnostics::Level::kOk, diagnostics::Basis::kNominal)), "");
  // Drift is what a fresh calibration corrects: reported, and the calibration still goes.
  EXPECT_EQ(
      refusal(converged(2), verdict(2, diagnostics::Level::kError, diagnostics::Basis::kDrift)),
      "");
  // An unobservable joint (six-dof base yaw) does not hold back the others.
  auto six = converged(6);
  six.joints[0].status = estimator::JointStatus::kUnobservable;
  EXPECT_EQ(refusal(six, verdict(6, diagnostics::Level::kOk, diagnostics::Basis::kUnobservable)),
            "");
}

TEST(VersionAcceptance, FailedInterruptedOrFlaggedCalibrationsAreNot) {
  const auto ok = verdict(2, diagnostics::Level::kOk, diagnostics::Basis::kNominal);
  auto failed = converged(2);
  failed.status = "failed";
  failed.joints[1].status = estimator::JointStatus::kDiverged;
  EXPECT_EQ(refusal(failed, ok), "the calibration ended failed");
  auto interrupted = converged(2);
  interrupted.interrupted = true;
  EXPECT_EQ(refusal(interrupted, ok), "the calibration was interrupted");
  auto none = converged(1);
  none.joints[0].status = estimator::JointStatus::kUnobservable;
  EXPECT_EQ(refusal(none, ok), "no joint converged");
  for (const auto basis : {diagnostics::Basis::kSelfTest, diagnostics::Basis::kCycleLimit}) {
    const auto why = refusal(converged(2), verdict(2, diagnostics::Level::kWarn, basis));
    EXPECT_NE(why.find("joint 2 failed its checks (WARN: m)"), std::string::npos) << why;
  }
}

TEST(VersionAcceptance, TheDeviceIsGivenOnlyItsValues) {
  auto result = converged(2);
  result.gravity_model.push_back({1, {0.0, 1.0, 0.0}, 0.25});
  result.trace.push_back({});
  const auto values = values_of(result);
  ASSERT_EQ(values.joints.size(), 2U);
  EXPECT_EQ(values.joints[1].gain_deg_per_v, 52.0);
  EXPECT_EQ(values.joints[1].offset_ci95_deg, result.joints[1].offset_ci95_deg);
  EXPECT_FALSE(std::isfinite(values.joints[1].inertia_kg_m2));
  EXPECT_TRUE(values.trace.empty());
  ASSERT_EQ(values.gravity_model.size(), 1U);
  EXPECT_EQ(values.gravity_model[0].first_moment_kg_m, 0.25);
  EXPECT_EQ(parse_activation(to_string(Activation::kRollback)), Activation::kRollback);
  EXPECT_EQ(parse_apply_status(to_string(ApplyStatus::kNotSupported)), ApplyStatus::kNotSupported);
  EXPECT_FALSE(parse_apply_status("maybe"));
}

}  // namespace
}  // namespace gravitas::daemon::calibration
