// Offsets on units whose motors differ from the datasheet. The offset fit reads torque through
// the datasheet's torque constants and shares the links' first moments between the joints' rows,
// so a unit whose second joint's motors are a few percent stronger than its first's put the
// difference into the offsets (two-link: 0.21 deg RMS over manufactured units, 0.5 deg at worst
// of seeds 1-10). The second-pose sweep (pose_sweep.hpp) makes that joint's torque scale
// identifiable and the offsets hold. Each case is a unit at a corner of the torque constant's
// tolerance, the joints' constants off in opposite directions (the worst case for the shared
// moments), at seeds not used to choose the sweep's settings; the same units without the sweep
// must miss, so the test can fail.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "tests/estimator/optimised_build.hpp"

namespace gravitas::estimator {
namespace {

// Joints' torque constants alternately above and below the datasheet by the full tolerance.
plant::DeviceModel opposed_motors(const char* device, double sign) {
  plant::DeviceModel unit = plant::load_device(device);
  const double t = unit.tolerances.torque_constant_relative;
  double s = sign;
  for (plant::JointTruth& j : unit.joints) {
    j.motor.torque_constant_n_m_per_a *= 1.0 + s * t;
    s = -s;
  }
  return unit;
}

// Worst |offset error| of the first two observable joints, degrees (the wrist's joints keep the
// datasheet's torque constants: docs/ESTIMATOR.md, "Known gaps").
double worst_offset_error(const plant::DeviceModel& unit, std::uint64_t seed,
                          const CalibrationOptions& options, std::string& where) {
  plant::SimulatedHand hand(unit, seed);
  const CalibrationResult r = calibrate(hand, options);
  double worst = 0.0;
  int counted = 0;
  for (const JointResult& j : r.joints) {
    if (j.status == JointStatus::kUnobservable || counted == 2) continue;
    ++counted;
    EXPECT_EQ(j.status, JointStatus::kConverged)
        << "seed " << seed << " joint " << j.joint << ": " << j.reason;
    const double e = std::abs(j.offset_deg - hand.true_offset_deg(j.joint - 1));
    if (!(e <= worst)) {
      worst = e;
      where = "joint " + std::to_string(j.joint);
    }
  }
  return worst;
}

TEST(TorqueConstantOffsets, SecondPoseKeepsOffsetsOnUnitsWithMismatchedMotors) {
  REQUIRE_OPTIMISED_BUILD();
  CalibrationOptions without = options_for(Method::kDefault);
  without.pose_sweep.distal_pose_scaled = 0.0;
  // The offsets of the two heaviest joints (the pair the second pose separates): 0.05 deg is
  // the six-dof accuracy the estimator holds on nominal units; two-link's measured RMS on
  // manufactured units is 0.006 / 0.018 deg.
  struct Case {
    const char* device;
    double sign;
    std::uint64_t seed;
  };
  for (const Case c :
       {Case{"two-link", 1.0, 701}, Case{"two-link", -1.0, 702}, Case{"six-dof", 1.0, 703}}) {
    const plant::DeviceModel unit = opposed_motors(c.device, c.sign);
    std::string where;
    const double with_sweep =
        worst_offset_error(unit, c.seed, options_for(Method::kDefault), where);
    EXPECT_LT(with_sweep, 0.05) << c.device << " seed " << c.seed << " sign " << c.sign << ", "
                                << where;
    const double without_sweep = worst_offset_error(unit, c.seed, without, where);
    EXPECT_GT(without_sweep, 0.2) << c.device << " seed " << c.seed << " sign " << c.sign
                                  << ": the case does not exercise the torque scale";
  }
}

}  // namespace
}  // namespace gravitas::estimator
