// The quick check on the real simulator: healthy units pass, a fault injected after the
// calibration fails the faulted joint with its cause, a stop ends the check at the sample it is
// seen, and a device without a converged calibration is sent to a full one without moving.
#include "estimator/quick_check.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <stop_token>
#include <string>

#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/unit_variation.hpp"
#include "tests/estimator/optimised_build.hpp"
#include "tests/estimator/stopping_hardware.hpp"

namespace gravitas::estimator {
namespace {

// One calibrated unit with its reference sweep. Later checks run on `later`, a fresh plant of the
// same device with other noise (at rest: the device some time after its calibration), as
// gravitasd builds each cycle's plant.
// `manufactured`: the seed's unit (plant::manufacture_unit, as gravitasd), else the nominal one.
struct Unit {
  Unit(const char* device, std::uint64_t seed, bool manufactured = false)
      : Unit(manufactured ? plant::manufacture_unit(plant::load_device(device), seed)
                          : plant::load_device(device),
             seed) {}
  Unit(const plant::DeviceModel& device, std::uint64_t seed)
      : hand(device, seed),
        later(device, seed + 1000003),
        model(make_calibration_model(hand.description(), options_for(Method::kDefault))),
        options(quick_check_options_for(hand.description())) {
    CalibrationData data;
    calibration = calibrate(model, data, hand);
    reference = check(model, options, check_data, hand, calibration, nullptr);
  }
  CheckResult check_now(const std::stop_token& stop = {}) {
    return check(model, options, check_data, later, calibration, &reference, stop);
  }
  plant::SimulatedHand hand;
  plant::SimulatedHand later;
  CalibrationModel model;
  QuickCheckOptions options;
  QuickCheckData check_data;
  CalibrationResult calibration;
  CheckResult reference;
};

TEST(QuickCheck, CauseNamesRoundTrip) {
  for (const CheckCause c :
       {CheckCause::kNone, CheckCause::kNotCalibrated, CheckCause::kSelfTest,
        CheckCause::kFitFailed, CheckCause::kGainChanged, CheckCause::kOffsetChanged,
        CheckCause::kTorqueChanged, CheckCause::kFrictionChanged, CheckCause::kResidualTooLarge}) {
    EXPECT_EQ(check_cause_from_string(to_string(c)), c) << to_string(c);
  }
  EXPECT_FALSE(check_cause_from_string("gain").has_value());
}

TEST(QuickCheck, RejectsThresholdsThatCannotPass) {
  QuickCheckOptions o;
  o.max_residual_growth = 1.0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = QuickCheckOptions{};
  o.period_s = 0.0;
  EXPECT_THROW(validate(o), std::invalid_argument);
}

TEST(QuickCheck, HealthyTwoLinkUnitsPassInAFewSecondsPerJoint) {
  REQUIRE_OPTIMISED_BUILD();
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Unit u("two-link", seed);
    ASSERT_EQ(u.calibration.status, "ok") << "seed " << seed;
    ASSERT_EQ(u.reference.status, "ok") << "seed " << seed;
    EXPECT_TRUE(u.reference.reference);
    const CheckResult r = u.check_now();
    EXPECT_EQ(r.status, "ok") << "seed " << seed;
    EXPECT_FALSE(r.needs_calibration) << "seed " << seed;
    EXPECT_FALSE(r.reference);
    for (const JointCheck& c : r.joints) {
      EXPECT_TRUE(c.checked) << "seed " << seed << " joint " << c.joint;
      EXPECT_TRUE(c.referenced) << "seed " << seed << " joint " << c.joint;
      EXPECT_TRUE(c.passed) << "seed " << seed << " joint " << c.joint << ": " << c.reason;
      EXPECT_LE(c.sim_time_s, 6.0) << "seed " << seed << " joint " << c.joint;
    }
  }
}

struct FaultCase {
  plant::FaultKind kind;
  double magnitude;
  int joint;  // 0-based
  CheckCause cause;
};

TEST(QuickCheck, AFaultAfterTheCalibrationFailsTheFaultedJointWithItsCause) {
  REQUIRE_OPTIMISED_BUILD();
  // The documented minimum detectable magnitudes (docs/HARNESS.md). An offset of joint 1 moves
  // joint 2's gravity torque too: the joint fit must still leave joint 2 passing.
  const FaultCase cases[] = {
      {plant::FaultKind::kSensorGain, 0.005, 0, CheckCause::kGainChanged},
      {plant::FaultKind::kSensorGain, 0.005, 1, CheckCause::kGainChanged},
      {plant::FaultKind::kSensorOffset, 0.2, 1, CheckCause::kOffsetChanged},
      {plant::FaultKind::kSensorOffset, 0.2, 0, CheckCause::kOffsetChanged},
      {plant::FaultKind::kMotorTorque, 0.05, 0, CheckCause::kTorqueChanged},
      {plant::FaultKind::kMotorTorque, 0.05, 1, CheckCause::kTorqueChanged},
      {plant::FaultKind::kTendonFriction, 0.3, 0, CheckCause::kFrictionChanged},
      {plant::FaultKind::kTendonFriction, 0.3, 1, CheckCause::kFrictionChanged},
  };
  for (const std::uint64_t seed : {3U, 11U}) {
    Unit u("two-link", seed);
    ASSERT_EQ(u.reference.status, "ok") << "seed " << seed;
    for (const FaultCase& f : cases) {
      const std::string where = "seed " + std::to_string(seed) + ", " +
                                std::string(plant::to_string(f.kind)) + " on joint " +
                                std::to_string(f.joint + 1);
      plant::FaultSpec spec;
      spec.kind = f.kind;
      spec.joint = f.joint;
      spec.magnitude = f.magnitude;
      spec.onset_s = u.later.state().time_s;
      u.later.inject(spec);
      const CheckResult r = u.check_now();
      u.later.clear_faults();
      EXPECT_TRUE(r.needs_calibration) << where;
      EXPECT_EQ(r.status, "failed") << where;
      const JointCheck& faulted = r.joints[static_cast<std::size_t>(f.joint)];
      EXPECT_FALSE(faulted.passed) << where;
      EXPECT_EQ(faulted.cause, f.cause) << where << ": " << faulted.reason;
      EXPECT_FALSE(faulted.reason.empty()) << where;
      const JointCheck& other = r.joints[static_cast<std::size_t>(1 - f.joint)];
      EXPECT_TRUE(other.passed) << where << ": the healthy joint failed: " << other.reason;
    }
    // Cleared again, the unit passes: the faults left nothing behind.
    const CheckResult cleared = u.check_now();
    EXPECT_EQ(cleared.status, "ok") << "seed " << seed;
    for (const JointCheck& c : cleared.joints) {
      EXPECT_TRUE(c.passed) << "seed " << seed << " joint " << c.joint << ": " << c.reason;
    }
  }
}

TEST(QuickCheck, AStuckSensorFailsItsJointsSelfTestAndLeavesTheOthersUnjudged) {
  REQUIRE_OPTIMISED_BUILD();
  Unit u("two-link", 3);
  ASSERT_EQ(u.reference.status, "ok");
  plant::FaultSpec spec;
  spec.kind = plant::FaultKind::kSensorStuck;
  spec.joint = 1;
  spec.onset_s = u.later.state().time_s;
  u.later.inject(spec);
  const CheckResult r = u.check_now();
  EXPECT_TRUE(r.needs_calibration);
  EXPECT_EQ(r.joints[1].cause, CheckCause::kSelfTest) << r.joints[1].reason;
  EXPECT_EQ(r.joints[1].self_test, FailureCause::kSensorStuck) << r.joints[1].reason;
  // Joint 1's sweep is fine, but without joint 2's its fit is not the reference's.
  EXPECT_TRUE(r.joints[0].passed) << r.joints[0].reason;
  EXPECT_FALSE(r.joints[0].referenced);
}

TEST(QuickCheck, WithoutAConvergedCalibrationNothingMovesAndAFullOneIsDue) {
  plant::SimulatedHand hand(plant::load_device("two-link"), 1);
  const CalibrationModel model =
      make_calibration_model(hand.description(), options_for(Method::kDefault));
  CalibrationResult last;
  last.device = "two-link";
  last.status = "failed";
  last.joints.resize(2);
  std::stop_source never;
  StoppingHardware hw(hand, -1, never);
  QuickCheckData data;
  const CheckResult r = check(model, QuickCheckOptions{}, data, hw, last, nullptr);
  EXPECT_EQ(hw.writes, 0);
  EXPECT_TRUE(r.needs_calibration);
  EXPECT_EQ(r.status, "failed");
  for (const JointCheck& c : r.joints) EXPECT_EQ(c.cause, CheckCause::kNotCalibrated);
}

TEST(QuickCheck, AStopEndsTheCheckAtTheSampleItIsSeenWithEveryJointLocked) {
  REQUIRE_OPTIMISED_BUILD();
  Unit u("two-link", 2);
  ASSERT_EQ(u.reference.status, "ok");
  std::stop_source never;
  StoppingHardware whole(u.later, -1, never);
  const CheckResult full =
      check(u.model, u.options, u.check_data, whole, u.calibration, &u.reference);
  ASSERT_EQ(full.status, "ok");
  ASSERT_GT(whole.writes, 1000);
  std::mt19937_64 rng(20261221);
  std::uniform_int_distribution<long> at(1, whole.writes - 1);
  for (int i = 0; i < 6; ++i) {
    const long stop_at = at(rng);
    const std::string where = "stop at command " + std::to_string(stop_at) + " of " +
                              std::to_string(whole.writes) + " (seed 20261221)";
    std::stop_source source;
    StoppingHardware hw(u.later, stop_at, source);
    const CheckResult r = check(u.model, u.options, u.check_data, hw, u.calibration, &u.reference,
                                source.get_token());
    EXPECT_TRUE(r.interrupted) << where;
    EXPECT_EQ(r.status, "interrupted") << where;
    EXPECT_FALSE(r.needs_calibration) << where;
    EXPECT_EQ(hw.writes, stop_at) << where;
    EXPECT_EQ(hw.writes_after_stop, 0) << where;
    for (int j = 0; j < u.later.joint_count(); ++j) {
      EXPECT_TRUE(u.later.is_locked(j)) << where << ": joint " << j + 1 << " left unlocked";
    }
  }
}

TEST(QuickCheck, MeasuredSpreadsAreShippedForTheEmbeddedModelsOnly) {
  for (const char* device : {"two-link", "six-dof"}) {
    const plant::DeviceModel model = plant::load_device(device);
    const QuickCheckOptions o = quick_check_options_for(model.description);
    ASSERT_EQ(o.joint_spread.size(), model.description.joints.size()) << device;
    EXPECT_NO_THROW(validate(o)) << device;
  }
  plant::DeviceModel renamed = plant::load_device("two-link");
  renamed.description.name = "my-hand";
  EXPECT_TRUE(quick_check_options_for(renamed.description).joint_spread.empty());
  QuickCheckOptions o;
  o.joint_spread = {CheckSpread{-0.001, 0.01}};
  EXPECT_THROW(validate(o), std::invalid_argument);
}

TEST(QuickCheck, HealthySixDofUnitsPassTheWristPitchOnItsMeasuredSpread) {
  REQUIRE_OPTIMISED_BUILD();
  // Units outside the ones the shipped spread was measured on (seeds 1-100). The wrist pitch
  // (joint 5) carries 0.011 N m of gravity: its drifts spread about five times wider than the
  // other joints', past the fixed floors (with those alone 8 of 20 healthy units failed it).
  for (const std::uint64_t seed : {7001U, 7002U, 7003U, 7004U}) {
    Unit u("six-dof", seed, true);
    ASSERT_EQ(u.calibration.status, "ok") << "seed " << seed;
    ASSERT_EQ(u.reference.status, "ok") << "seed " << seed;
    const CheckResult r = u.check_now();
    EXPECT_EQ(r.status, "ok") << "seed " << seed;
    for (const JointCheck& c : r.joints) {
      const bool observable = u.calibration.joints[static_cast<std::size_t>(c.joint - 1)].status !=
                              JointStatus::kUnobservable;
      EXPECT_EQ(c.checked, observable) << "seed " << seed << " joint " << c.joint;
      EXPECT_TRUE(c.passed) << "seed " << seed << " joint " << c.joint << ": " << c.reason;
    }
    const JointCheck& wrist = r.joints[4];
    EXPECT_GT(wrist.max_offset_drift_deg, 2.0 * u.options.max_offset_drift_deg) << "seed " << seed;
    EXPECT_GT(wrist.max_gain_drift, 2.0 * u.options.max_gain_drift) << "seed " << seed;
  }
}

}  // namespace
}  // namespace gravitas::estimator
