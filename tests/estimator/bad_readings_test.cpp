// Bad sensor samples (NaN, saturated ADC channels) fed to a full calibration on the real simulator
// through a small HardwareInterface wrapper: no crash, no NaN estimate, and a non-converged verdict
// with a reason for the joint whose channel misbehaves, while the other joint still converges.
// Optimised builds only (full calibrations).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/hardware_interface.hpp"
#include "plant/simulated_hand.hpp"
#include "tests/estimator/optimised_build.hpp"

namespace gravitas::estimator {
namespace {

enum class Corruption : std::uint8_t {
  kNanFlagged,         ///< every n-th position sample NaN, status kInvalid
  kNanUnflagged,       ///< every n-th position sample NaN, status still kOk (a lying driver)
  kVelocityNan,        ///< every n-th velocity sample NaN, status kInvalid
  kSaturatedPosition,  ///< position clipped at a rail inside the joint range, status kSaturated
  kInfiniteUnflagged,  ///< every n-th position sample +inf, status kOk
};

const char* name(Corruption c) {
  switch (c) {
    case Corruption::kNanFlagged:
      return "NaN flagged invalid";
    case Corruption::kNanUnflagged:
      return "NaN flagged ok";
    case Corruption::kVelocityNan:
      return "velocity NaN";
    case Corruption::kSaturatedPosition:
      return "position saturated";
    case Corruption::kInfiniteUnflagged:
      return "+inf flagged ok";
  }
  return "?";
}

// Passes everything through to the simulator, corrupting one joint's readings.
class CorruptingHardware final : public plant::HardwareInterface {
 public:
  CorruptingHardware(plant::HardwareInterface& inner, int joint, Corruption kind, int every_n)
      : inner_(inner), joint_(joint), kind_(kind), every_n_(every_n) {
    const auto& jd = inner.description().joints[static_cast<std::size_t>(joint)];
    // The rail sits at 60 % of the half range: the +/-85 % excitation crosses it every sweep.
    rail_v_ =
        0.5 * (jd.limit_min_v + jd.limit_max_v) + 0.6 * 0.5 * (jd.limit_max_v - jd.limit_min_v);
  }

  [[nodiscard]] const plant::DeviceDescription& description() const override {
    return inner_.description();
  }
  plant::ReturnType read(plant::SensorReading& r) override {
    const plant::ReturnType rt = inner_.read(r);
    const auto u = static_cast<std::size_t>(joint_);
    const bool hit = ++count_ % every_n_ == 0;
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    switch (kind_) {
      case Corruption::kNanFlagged:
        if (hit) {
          r.position_v(joint_) = nan;
          r.position_status[u] = plant::ChannelStatus::kInvalid;
        }
        break;
      case Corruption::kNanUnflagged:
        if (hit) r.position_v(joint_) = nan;
        break;
      case Corruption::kVelocityNan:
        if (hit) {
          r.velocity_v_per_s(joint_) = nan;
          r.velocity_status[u] = plant::ChannelStatus::kInvalid;
        }
        break;
      case Corruption::kSaturatedPosition:
        if (r.position_v(joint_) > rail_v_) {
          r.position_v(joint_) = rail_v_;
          r.position_status[u] = plant::ChannelStatus::kSaturated;
        }
        break;
      case Corruption::kInfiniteUnflagged:
        if (hit) r.position_v(joint_) = std::numeric_limits<double>::infinity();
        break;
    }
    return rt;
  }
  plant::ReturnType write(const plant::MotorCommand& c) override { return inner_.write(c); }
  plant::ReturnType lock(int joint) override { return inner_.lock(joint); }
  plant::ReturnType unlock(int joint) override { return inner_.unlock(joint); }
  [[nodiscard]] bool is_locked(int joint) const override { return inner_.is_locked(joint); }

 private:
  plant::HardwareInterface& inner_;
  int joint_;
  Corruption kind_;
  int every_n_;
  long count_ = 0;
  double rail_v_ = 0.0;
};

TEST(CalibrationBadReadings, NanAndSaturatedSamplesGiveNoNanAndAReasonedVerdict) {
  REQUIRE_OPTIMISED_BUILD();
  constexpr std::uint64_t kSeed = 7;
  const Corruption kinds[] = {Corruption::kNanFlagged, Corruption::kNanUnflagged,
                              Corruption::kVelocityNan, Corruption::kSaturatedPosition,
                              Corruption::kInfiniteUnflagged};
  for (const Corruption kind : kinds) {
    for (int joint = 0; joint < 2; ++joint) {
      plant::SimulatedHand hand(plant::load_device("two-link"), kSeed);
      // Every 20th sample: 5 % of the samples, above the 1 % the verdict tolerates.
      CorruptingHardware hw(hand, joint, kind, 20);
      const std::string where =
          std::string(name(kind)) + " on joint " + std::to_string(joint + 1) + " (seed 7)";
      CalibrationResult r;
      ASSERT_NO_THROW(r = calibrate(hw, options_for(Method::kDefault))) << where;
      ASSERT_EQ(r.joints.size(), 2U) << where;
      for (const JointResult& j : r.joints) {
        const std::string w = where + ", result of joint " + std::to_string(j.joint);
        const bool corrupted = j.joint == joint + 1;
        // The adaptive estimates ran through the 1 kHz loop with the bad samples: they must stay
        // numbers. The joint with clean readings must report every estimate. The corrupted one
        // may leave a batch estimate out (NaN is the "not available" marker, and then its verdict
        // says why) but never reports an infinite one.
        ASSERT_FALSE(j.polynomial.empty()) << w;
        for (double c : j.polynomial) EXPECT_TRUE(std::isfinite(c)) << w << ": polynomial " << c;
        for (double v : {j.gain_deg_per_v, j.offset_deg, j.inertia_kg_m2, j.gravity_moment_n_m,
                         j.torque_residual_rms_n_m}) {
          if (corrupted) {
            EXPECT_FALSE(std::isinf(v)) << w << ": an infinite estimate";
          } else {
            EXPECT_TRUE(std::isfinite(v)) << w << ": an estimate is missing or not finite";
          }
        }
        if (!corrupted) {
          EXPECT_EQ(j.status, JointStatus::kConverged) << w << ": " << j.reason;
        }
      }
      const JointResult& bad = r.joints[static_cast<std::size_t>(joint)];
      EXPECT_NE(bad.status, JointStatus::kConverged) << where;
      EXPECT_NE(bad.status, JointStatus::kUnobservable) << where;
      EXPECT_FALSE(bad.reason.empty()) << where;
      EXPECT_EQ(r.status, "failed") << where;
    }
  }
}

}  // namespace
}  // namespace gravitas::estimator
