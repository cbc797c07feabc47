// Safety around motion in the estimator's command path: the device is asked before every joint
// moves and a refusal ends the run with nothing moved after it; a device taken over mid-run
// (write() answering kNotPermitted) ends it at that sample, braked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/hardware_interface.hpp"
#include "plant/simulated_hand.hpp"
#include "tests/estimator/optimised_build.hpp"

namespace gravitas::estimator {
namespace {

// Passes everything to the simulator; permits motion for the first `permitted_unlocks` unlocks
// only, and is taken over at the `take_over_at`-th command (-1: never). Records the fastest
// joint velocity it read.
class GuardedHardware final : public plant::HardwareInterface {
 public:
  GuardedHardware(plant::HardwareInterface& inner, int permitted_unlocks, long take_over_at)
      : inner_(inner), permitted_unlocks_(permitted_unlocks), take_over_at_(take_over_at) {}
  [[nodiscard]] const plant::DeviceDescription& description() const override {
    return inner_.description();
  }
  plant::ReturnType read(plant::SensorReading& r) override {
    const auto status = inner_.read(r);
    for (int j = 0; j < joint_count(); ++j) {
      max_speed_v_per_s[static_cast<std::size_t>(j)] =
          std::max(max_speed_v_per_s[static_cast<std::size_t>(j)], std::abs(r.velocity_v_per_s(j)));
    }
    return status;
  }
  plant::ReturnType write(const plant::MotorCommand& c) override {
    if (taken_over_) {
      ++writes_after_refusal;
      return plant::ReturnType::kNotPermitted;
    }
    if (refused_) ++writes_after_refusal;
    if (++writes == take_over_at_) {
      taken_over_ = true;
      return plant::ReturnType::kNotPermitted;
    }
    return inner_.write(c);
  }
  plant::ReturnType lock(int joint) override { return inner_.lock(joint); }
  plant::ReturnType unlock(int joint) override {
    ++unlocks;
    return inner_.unlock(joint);
  }
  [[nodiscard]] bool is_locked(int joint) const override { return inner_.is_locked(joint); }
  [[nodiscard]] plant::MotionPermission is_motion_permitted() override {
    ++asked;
    if (taken_over_) return {false, "taken over"};
    if (asked > permitted_unlocks_) {
      refused_ = true;
      return {false, "an operator holds the handle"};
    }
    return {};
  }

  long writes = 0;
  long writes_after_refusal = 0;
  int unlocks = 0;
  int asked = 0;
  std::array<double, plant::kMaxJoints> max_speed_v_per_s{};

 private:
  plant::HardwareInterface& inner_;
  int permitted_unlocks_;
  long take_over_at_;
  bool refused_ = false;
  bool taken_over_ = false;
};

TEST(MotionSafety, ARefusalBeforeTheFirstJointMovesNothing) {
  plant::SimulatedHand hand(plant::load_device("two-link"), 2);
  GuardedHardware hw(hand, 0, -1);
  const CalibrationResult r = calibrate(hw, options_for(Method::kDefault));
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.interruption, Interruption::kMotionNotPermitted);
  EXPECT_EQ(r.interruption_reason, "motion is not permitted: an operator holds the handle");
  EXPECT_EQ(hw.writes, 0);
  EXPECT_EQ(hw.unlocks, 0);
  EXPECT_EQ(r.sim_time_s, 0.0);
  for (int j = 0; j < hand.joint_count(); ++j) EXPECT_TRUE(hand.is_locked(j));
}

TEST(MotionSafety, ARefusalBeforeTheSecondJointEndsTheRunThere) {
  REQUIRE_OPTIMISED_BUILD();
  plant::SimulatedHand hand(plant::load_device("two-link"), 2);
  GuardedHardware hw(hand, 1, -1);
  const CalibrationResult r = calibrate(hw, options_for(Method::kDefault));
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.interruption, Interruption::kMotionNotPermitted);
  EXPECT_EQ(hw.unlocks, 1) << "joint 2 must not be released";
  EXPECT_EQ(hw.writes_after_refusal, 0);
  EXPECT_GT(r.sim_time_s, 1.0) << "joint 1 was calibrated first";
  for (int j = 0; j < hand.joint_count(); ++j) EXPECT_TRUE(hand.is_locked(j));
  for (const JointResult& j : r.joints) EXPECT_TRUE(std::isnan(j.gain_deg_per_v));
}

TEST(MotionSafety, ATakeOverEndsTheRunAtThatSampleBraked) {
  for (const long at : {1L, 777L, 12345L}) {
    SCOPED_TRACE("taken over at command " + std::to_string(at));
    plant::SimulatedHand hand(plant::load_device("two-link"), 4);
    GuardedHardware hw(hand, 100, at);
    const CalibrationResult r = calibrate(hw, options_for(Method::kDefault));
    EXPECT_TRUE(r.interrupted);
    EXPECT_EQ(r.interruption, Interruption::kTakenOver);
    EXPECT_EQ(hw.writes, at) << "a command was sent after the device refused one";
    EXPECT_EQ(hw.writes_after_refusal, 0);
    EXPECT_NEAR(r.interrupted_at_s, static_cast<double>(at - 1) * hand.period_s(), 1e-9);
    for (int j = 0; j < hand.joint_count(); ++j) EXPECT_TRUE(hand.is_locked(j));
  }
}

}  // namespace
}  // namespace gravitas::estimator
