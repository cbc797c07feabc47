// The antagonism test adds the same current to both motors of a joint even where the loaded
// motor is near its current limit: clipped per motor, the motor with less headroom added less and
// the difference drove the joint, which read as a broken tendon on healthy units. These are the
// six-dof units among seeds 1-100 whose wrist roll (joint 4) holds its mid-range pose with the
// loaded motor within 0.5 A (the test current) of its 1.5 A limit: each failed its calibration
// with tendon_antagonism (41-48 % of one tendon's pull, limit 40 %) before the equal clip. A broken
// tendon on that joint still fails it.
#include <gtest/gtest.h>

#include <string>

#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/unit_variation.hpp"
#include "tests/estimator/optimised_build.hpp"

namespace gravitas::estimator {
namespace {

TEST(AntagonismHeadroom, HealthyUnitsWithLittleHeadroomPassAndABrokenTendonStillFails) {
  REQUIRE_OPTIMISED_BUILD();
  const plant::DeviceModel nominal = plant::load_device("six-dof");
  const CalibrationModel model =
      make_calibration_model(nominal.description, options_for(Method::kDefault));
  CalibrationData data;
  for (const std::uint64_t seed : {25U, 32U, 34U, 58U}) {
    const plant::DeviceModel unit = plant::manufacture_unit(nominal, seed);
    plant::SimulatedHand hand(unit, seed);
    const CalibrationResult r = calibrate(model, data, hand);
    EXPECT_EQ(r.status, "ok") << "seed " << seed;
    const JointResult& wrist_roll = r.joints[3];
    EXPECT_EQ(wrist_roll.status, JointStatus::kConverged)
        << "seed " << seed << ": " << wrist_roll.reason;
    EXPECT_NE(wrist_roll.cause, FailureCause::kTendonAntagonism)
        << "seed " << seed << ": " << wrist_roll.reason;
  }
  const std::uint64_t seed = 34;
  plant::SimulatedHand broken(plant::manufacture_unit(nominal, seed), seed);
  plant::FaultSpec fault;
  fault.kind = plant::FaultKind::kTendonBreak;
  fault.joint = 3;
  broken.inject(fault);
  const CalibrationResult r = calibrate(model, data, broken);
  EXPECT_NE(r.status, "ok");
  EXPECT_NE(r.joints[3].status, JointStatus::kConverged) << r.joints[3].reason;
}

}  // namespace
}  // namespace gravitas::estimator
