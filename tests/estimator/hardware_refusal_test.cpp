// A device that refuses a lock, unlock or command: the joint's verdict says so with its own cause
// (never a converged joint the device would not brake), and the other joint still calibrates.
#include <gtest/gtest.h>

#include <string>

#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/hardware_interface.hpp"
#include "plant/simulated_hand.hpp"
#include "tests/estimator/optimised_build.hpp"

namespace gravitas::estimator {
namespace {

enum class Refuse : std::uint8_t { kUnlock, kLock, kCommandAfterUnlock };

// Passes everything to the simulator but refuses one call for joint `joint`.
class RefusingHardware final : public plant::HardwareInterface {
 public:
  RefusingHardware(plant::HardwareInterface& inner, int joint, Refuse what)
      : inner_(inner), joint_(joint), what_(what) {}
  [[nodiscard]] const plant::DeviceDescription& description() const override {
    return inner_.description();
  }
  plant::ReturnType read(plant::SensorReading& r) override { return inner_.read(r); }
  plant::ReturnType write(const plant::MotorCommand& c) override {
    // Some time into the joint's own phases.
    if (what_ == Refuse::kCommandAfterUnlock && unlocked_ && ++commands_ > 3000) {
      return plant::ReturnType::kError;
    }
    return inner_.write(c);
  }
  plant::ReturnType lock(int joint) override {
    if (joint == joint_) unlocked_ = false;
    // The first lock (at the start) is granted; the one after the joint's phases is refused.
    if (what_ == Refuse::kLock && joint == joint_ && ++locks_ > 1) return plant::ReturnType::kError;
    return inner_.lock(joint);
  }
  plant::ReturnType unlock(int joint) override {
    if (what_ == Refuse::kUnlock && joint == joint_) return plant::ReturnType::kError;
    if (joint == joint_) unlocked_ = true;
    return inner_.unlock(joint);
  }
  [[nodiscard]] bool is_locked(int joint) const override { return inner_.is_locked(joint); }

 private:
  plant::HardwareInterface& inner_;
  int joint_;
  Refuse what_;
  bool unlocked_ = false;
  long commands_ = 0;
  int locks_ = 0;
};

TEST(HardwareRefusal, TheRefusedJointSaysSoAndTheOtherStillConverges) {
  REQUIRE_OPTIMISED_BUILD();
  for (const Refuse what : {Refuse::kUnlock, Refuse::kLock, Refuse::kCommandAfterUnlock}) {
    const int refused = 1;  // joint 2 (0-based 1): joint 1 calibrates first, untouched
    plant::SimulatedHand hand(plant::load_device("two-link"), 3);
    RefusingHardware hw(hand, refused, what);
    const CalibrationResult r = calibrate(hw, options_for(Method::kDefault));
    const std::string where = "refusal " + std::to_string(static_cast<int>(what)) + " (seed 3)";
    ASSERT_EQ(r.joints.size(), 2U) << where;
    const JointResult& bad = r.joints[refused];
    EXPECT_EQ(bad.cause, FailureCause::kHardwareRefused) << where << ": " << bad.reason;
    EXPECT_NE(bad.status, JointStatus::kConverged) << where;
    EXPECT_NE(bad.reason.find("refused"), std::string::npos) << where << ": " << bad.reason;
    EXPECT_EQ(r.status, "failed") << where;
    const JointResult& good = r.joints[0];
    EXPECT_EQ(good.status, JointStatus::kConverged) << where << ": " << good.reason;
  }
}

}  // namespace
}  // namespace gravitas::estimator
