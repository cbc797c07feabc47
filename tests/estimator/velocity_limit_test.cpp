// The description's velocity limit is enforced in every moving phase: a joint read faster than
// its limit is braked before another command is written, moves no more in the cycle and is
// reported with its own cause, while the other joints calibrate; a limit above every speed the
// procedure reaches changes nothing, bit for bit.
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

// The simulator with per-joint velocity limits in its description; records each joint's fastest
// reading while unlocked and the commands written while a joint over its limit was unlocked.
class LimitedHardware final : public plant::HardwareInterface {
 public:
  LimitedHardware(plant::HardwareInterface& inner, const std::vector<double>& limits_v_per_s)
      : inner_(inner), description_(inner.description()) {
    for (std::size_t j = 0; j < limits_v_per_s.size(); ++j) {
      description_.joints[j].velocity_limit_v_per_s = limits_v_per_s[j];
    }
    peak_v_per_s_.assign(description_.joints.size(), 0.0);
    over_.assign(description_.joints.size(), false);
  }
  [[nodiscard]] const plant::DeviceDescription& description() const override {
    return description_;
  }
  plant::ReturnType read(plant::SensorReading& r) override {
    const auto status = inner_.read(r);
    for (std::size_t j = 0; j < peak_v_per_s_.size(); ++j) {
      if (inner_.is_locked(static_cast<int>(j))) continue;
      const double v = std::abs(r.velocity_v_per_s(static_cast<Eigen::Index>(j)));
      peak_v_per_s_[j] = std::max(peak_v_per_s_[j], v);
      const double limit = description_.joints[j].velocity_limit_v_per_s;
      if (limit > 0.0 && v > limit) over_[j] = true;
    }
    return status;
  }
  plant::ReturnType write(const plant::MotorCommand& c) override {
    for (std::size_t j = 0; j < over_.size(); ++j) {
      if (over_[j] && !inner_.is_locked(static_cast<int>(j))) ++commands_while_over_;
    }
    return inner_.write(c);
  }
  plant::ReturnType lock(int joint) override {
    over_[static_cast<std::size_t>(joint)] = false;
    return inner_.lock(joint);
  }
  plant::ReturnType unlock(int joint) override { return inner_.unlock(joint); }
  [[nodiscard]] bool is_locked(int joint) const override { return inner_.is_locked(joint); }

  [[nodiscard]] double peak_v_per_s(int joint) const {
    return peak_v_per_s_[static_cast<std::size_t>(joint)];
  }
  [[nodiscard]] long commands_while_over() const { return commands_while_over_; }

 private:
  plant::HardwareInterface& inner_;
  plant::DeviceDescription description_;
  std::vector<double> peak_v_per_s_;
  std::vector<bool> over_;
  long commands_while_over_ = 0;
};

TEST(VelocityLimit, AJointOverItsLimitIsBrakedAtOnceAndTheOtherStillConverges) {
  REQUIRE_OPTIMISED_BUILD();
  for (const std::uint64_t seed : {3U, 8U}) {
    plant::SimulatedHand free_hand(plant::load_device("two-link"), seed);
    LimitedHardware unlimited(free_hand, {0.0, 0.0});
    const CalibrationResult reference = calibrate(unlimited, options_for(Method::kDefault));
    ASSERT_EQ(reference.status, "ok") << "seed " << seed;
    const double peak = unlimited.peak_v_per_s(1);
    ASSERT_GT(peak, 0.0) << "seed " << seed;

    plant::SimulatedHand hand(plant::load_device("two-link"), seed);
    LimitedHardware limited(hand, {0.0, 0.6 * peak});
    const CalibrationResult r = calibrate(limited, options_for(Method::kDefault));
    const std::string where =
        "seed " + std::to_string(seed) + ", joint 2 limit " + std::to_string(0.6 * peak) + " V/s";
    ASSERT_EQ(r.joints.size(), 2U) << where;
    EXPECT_EQ(r.joints[1].cause, FailureCause::kVelocityLimit)
        << where << ": " << r.joints[1].reason;
    EXPECT_NE(r.joints[1].status, JointStatus::kConverged) << where;
    EXPECT_NE(r.joints[1].reason.find("faster than its velocity limit"), std::string::npos)
        << where << ": " << r.joints[1].reason;
    EXPECT_EQ(limited.commands_while_over(), 0) << where << ": braked before the next command";
    EXPECT_LE(limited.peak_v_per_s(1), 0.6 * peak * 1.5) << where << ": stopped near the limit";
    EXPECT_EQ(r.joints[0].status, JointStatus::kConverged) << where << ": " << r.joints[0].reason;
    EXPECT_EQ(r.status, "failed") << where;
  }
}

TEST(VelocityLimit, ALimitAboveEverySpeedReachedChangesNothing) {
  REQUIRE_OPTIMISED_BUILD();
  const std::uint64_t seed = 5;
  plant::SimulatedHand free_hand(plant::load_device("two-link"), seed);
  LimitedHardware unlimited(free_hand, {0.0, 0.0});
  const CalibrationResult reference = calibrate(unlimited, options_for(Method::kDefault));
  plant::SimulatedHand hand(plant::load_device("two-link"), seed);
  LimitedHardware limited(hand, {1.5 * unlimited.peak_v_per_s(0), 1.5 * unlimited.peak_v_per_s(1)});
  const CalibrationResult r = calibrate(limited, options_for(Method::kDefault));
  ASSERT_EQ(r.joints.size(), reference.joints.size());
  for (std::size_t j = 0; j < r.joints.size(); ++j) {
    EXPECT_EQ(r.joints[j].status, reference.joints[j].status) << "seed " << seed << " joint " << j;
    EXPECT_EQ(r.joints[j].gain_deg_per_v, reference.joints[j].gain_deg_per_v) << "seed " << seed;
    EXPECT_EQ(r.joints[j].offset_deg, reference.joints[j].offset_deg) << "seed " << seed;
  }
}

}  // namespace
}  // namespace gravitas::estimator
