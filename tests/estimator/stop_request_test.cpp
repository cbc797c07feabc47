// A stop request ends a calibration at the sample it is seen: the simulator counts every command
// written after the request (there must be none), every joint is locked when calibrate returns,
// and the result is marked interrupted and claims no estimate. Stop points are seeded and spread
// over the whole procedure (friction, gain phases, probes, offsets) of both device models.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <stop_token>
#include <string>

#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/hardware_interface.hpp"
#include "plant/simulated_hand.hpp"
#include "tests/estimator/optimised_build.hpp"
#include "tests/estimator/stopping_hardware.hpp"

namespace gravitas::estimator {
namespace {

long commands_of_a_whole_run(const char* device) {
  plant::SimulatedHand hand(plant::load_device(device), 1);
  std::stop_source never;
  StoppingHardware hw(hand, -1, never);
  const CalibrationResult r = calibrate(hw, options_for(Method::kDefault), never.get_token());
  EXPECT_FALSE(r.interrupted);
  EXPECT_EQ(r.status, "ok") << device;
  return hw.writes;
}

void expect_clean_stops(const char* device, int stops, std::uint64_t seed) {
  const long total = commands_of_a_whole_run(device);
  ASSERT_GT(total, 1000) << device;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<long> at(1, total - 1);
  for (int i = 0; i < stops; ++i) {
    const long stop_at = at(rng);
    const std::string where = std::string(device) + ", stop at command " + std::to_string(stop_at) +
                              " of " + std::to_string(total) + " (seed " + std::to_string(seed) +
                              ")";
    plant::SimulatedHand hand(plant::load_device(device), 1);
    std::stop_source source;
    StoppingHardware hw(hand, stop_at, source);
    const CalibrationResult r = calibrate(hw, options_for(Method::kDefault), source.get_token());
    EXPECT_TRUE(r.interrupted) << where;
    EXPECT_EQ(r.status, "interrupted") << where;
    EXPECT_EQ(hw.writes, stop_at) << where << ": commands were written after the stop";
    EXPECT_EQ(hw.writes_after_stop, 0) << where;
    // A phase ends after the read of the sample whose command it no longer writes; each
    // remaining step of the procedure reads at most once more before it sees the stop.
    EXPECT_LE(hw.reads_after_stop, 40) << where;
    for (int j = 0; j < hand.joint_count(); ++j) {
      EXPECT_TRUE(hand.is_locked(j)) << where << ": joint " << j + 1 << " left unlocked";
    }
    ASSERT_EQ(r.joints.size(), static_cast<std::size_t>(hand.joint_count())) << where;
    for (const JointResult& j : r.joints) {
      EXPECT_NE(j.status, JointStatus::kConverged) << where;
      EXPECT_TRUE(std::isnan(j.gain_deg_per_v)) << where << ": an interrupted run claims a gain";
    }
    EXPECT_TRUE(r.gravity_model.empty()) << where;
  }
}

TEST(StopRequest, EndsATwoLinkCalibrationAtTheSampleItIsSeenWithEveryJointLocked) {
  REQUIRE_OPTIMISED_BUILD();
  expect_clean_stops("two-link", 12, 20261220);
}

TEST(StopRequest, EndsASixDofCalibrationAtTheSampleItIsSeenWithEveryJointLocked) {
  REQUIRE_OPTIMISED_BUILD();
  // Six-dof runs take seconds each: two stops, placed by the seed anywhere in the procedure.
  expect_clean_stops("six-dof", 2, 620);
}

TEST(StopRequest, ARequestBeforeTheFirstSampleMovesNothing) {
  plant::SimulatedHand hand(plant::load_device("two-link"), 1);
  std::stop_source source;
  source.request_stop();
  StoppingHardware hw(hand, -1, source);
  const CalibrationResult r = calibrate(hw, options_for(Method::kDefault), source.get_token());
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(hw.writes, 0);
  EXPECT_TRUE(hand.is_locked(0));
  EXPECT_TRUE(hand.is_locked(1));
}

}  // namespace
}  // namespace gravitas::estimator
