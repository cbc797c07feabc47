// Acceptance tests of the calibration on the real simulator (plant::SimulatedHand), fixed seeds.
// Each full calibration simulates 30 s (two-link) to 70 s (six-dof) of device time; in an
// unoptimised build that takes
// minutes, so these tests run in optimised builds (the release preset, which CI uses) and skip
// otherwise.
#include "estimator/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "plant/device_loader.hpp"
#include "plant/fault.hpp"
#include "plant/simulated_hand.hpp"
#include "tests/estimator/optimised_build.hpp"

namespace gravitas::estimator {
namespace {

CalibrationResult run(const char* device, Method method, std::uint64_t seed,
                      plant::SimulatedHand** out_hand = nullptr) {
  static thread_local std::unique_ptr<plant::SimulatedHand> hand;
  hand = std::make_unique<plant::SimulatedHand>(plant::load_device(device), seed);
  if (out_hand != nullptr) *out_hand = hand.get();
  CalibrationResult r = calibrate(*hand, options_for(method));
  for (auto& j : r.joints) {
    j.true_gain_deg_per_v = hand->true_gain_deg_per_v(j.joint - 1);
    j.true_offset_deg = hand->true_offset_deg(j.joint - 1);
  }
  return r;
}

double gain_error(const JointResult& j) { return j.gain_deg_per_v / j.true_gain_deg_per_v - 1.0; }
double offset_error(const JointResult& j) { return j.offset_deg - j.true_offset_deg; }

TEST(CalibrationAcceptance, PaperModeWithinPaperEnvelope) {
  REQUIRE_OPTIMISED_BUILD();
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const CalibrationResult r = run("two-link", Method::kPaper, seed);
    for (const auto& j : r.joints) {
      EXPECT_LT(std::abs(gain_error(j)), 0.05) << "seed " << seed << " joint " << j.joint;
      EXPECT_LT(std::abs(offset_error(j)), 1.0) << "seed " << seed << " joint " << j.joint;
    }
  }
}

TEST(CalibrationAcceptance, DefaultModeFiveTimesInsideThePaper) {
  REQUIRE_OPTIMISED_BUILD();
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const CalibrationResult r = run("two-link", Method::kDefault, seed);
    EXPECT_EQ(r.status, "ok") << "seed " << seed;
    for (const auto& j : r.joints) {
      EXPECT_EQ(j.status, JointStatus::kConverged) << "seed " << seed << ": " << j.reason;
      EXPECT_LE(std::abs(gain_error(j)), 0.003) << "seed " << seed << " joint " << j.joint;
      EXPECT_LE(std::abs(offset_error(j)), 0.2) << "seed " << seed << " joint " << j.joint;
      EXPECT_LE(j.converged_after_s, 15.0) << "seed " << seed << " joint " << j.joint;
    }
  }
}

// The product's limits on the nominal unit, seeds 1-10: gains within 0.05 %, offsets within
// 0.02 deg, in at most 30 s of device time. Measured: worst 0.013 % and 0.012 deg, 29.97 s on
// every seed (35.0 s with the second joint's move before the second-pose sweep and 4 s gain
// periods; beta2 0.022 deg with the gravity fits' samples above half the sweep speed).
TEST(CalibrationAcceptance, DefaultModeWithinTheProductLimitsInThirtySeconds) {
  REQUIRE_OPTIMISED_BUILD();
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const CalibrationResult r = run("two-link", Method::kDefault, seed);
    EXPECT_LE(r.sim_time_s, 30.0) << "seed " << seed;
    for (const auto& j : r.joints) {
      ASSERT_EQ(j.status, JointStatus::kConverged) << "seed " << seed << ": " << j.reason;
      EXPECT_LE(std::abs(gain_error(j)), 0.0005) << "seed " << seed << " joint " << j.joint;
      EXPECT_LE(std::abs(offset_error(j)), 0.02) << "seed " << seed << " joint " << j.joint;
    }
  }
}

TEST(CalibrationAcceptance, IntervalsCoverTheTruth) {
  REQUIRE_OPTIMISED_BUILD();
  int trials = 0;
  int covered[2][2] = {{0, 0}, {0, 0}};
  for (std::uint64_t seed = 101; seed <= 200; ++seed, ++trials) {
    const CalibrationResult r = run("two-link", Method::kDefault, seed);
    for (const auto& j : r.joints) {
      const auto i = static_cast<std::size_t>(j.joint - 1);
      if (j.gain_ci95_deg_per_v[0] <= j.true_gain_deg_per_v &&
          j.true_gain_deg_per_v <= j.gain_ci95_deg_per_v[1]) {
        ++covered[i][0];
      }
      if (j.offset_ci95_deg[0] <= j.true_offset_deg && j.true_offset_deg <= j.offset_ci95_deg[1]) {
        ++covered[i][1];
      }
    }
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_GE(covered[i][0], 90) << "alpha" << i + 1 << " covered in " << covered[i][0] << " of "
                                 << trials << " (seeds 101..200)";
    EXPECT_GE(covered[i][1], 90) << "beta" << i + 1 << " covered in " << covered[i][1] << " of "
                                 << trials << " (seeds 101..200)";
  }
}

// Six-dof: every gravity-observable joint converged within the two-link bounds, the
// base yaw unobservable with its reason. It passes since the drums were sized to hold gravity with
// margin and the gain phase's tracking weight scales with each joint's K_D (docs/ESTIMATOR.md);
// measured on seeds 1-10, worst |gain error| 0.044 %, worst |offset error| 0.024 deg, device
// time 68.8 s on average and 71.2 s at most. The product's limits: 0.1 %, 0.05 deg, 90 s.
TEST(CalibrationAcceptance, SixDofObservableJointsWithinBounds) {
  REQUIRE_OPTIMISED_BUILD();
  const CalibrationResult r = run("six-dof", Method::kDefault, 1);
  EXPECT_LE(r.sim_time_s, 90.0);
  int unobservable = 0;
  for (const auto& j : r.joints) {
    if (j.status == JointStatus::kUnobservable) {
      ++unobservable;
      EXPECT_FALSE(j.reason.empty()) << "joint " << j.joint;
      continue;
    }
    EXPECT_EQ(j.status, JointStatus::kConverged) << "joint " << j.joint << ": " << j.reason;
    EXPECT_LE(std::abs(gain_error(j)), 0.001) << "joint " << j.joint;
    EXPECT_LE(std::abs(offset_error(j)), 0.05) << "joint " << j.joint;
  }
  EXPECT_GE(unobservable, 1) << "the base yaw joint is unobservable by design";
  EXPECT_EQ(r.joints.front().status, JointStatus::kUnobservable);
}

// On six-dof (whatever the estimates): the base yaw is reported unobservable with its reason, and
// every joint that is not converged says why, with no NaN leaking into converged estimates.
TEST(CalibrationAcceptance, SixDofVerdictsCarryReasons) {
  REQUIRE_OPTIMISED_BUILD();
  const CalibrationResult r = run("six-dof", Method::kDefault, 1);
  ASSERT_EQ(r.joints.size(), 6u);
  EXPECT_EQ(r.joints.front().status, JointStatus::kUnobservable);
  for (const auto& j : r.joints) {
    if (j.status == JointStatus::kConverged) {
      EXPECT_TRUE(std::isfinite(j.gain_deg_per_v)) << "joint " << j.joint;
      EXPECT_TRUE(std::isfinite(j.offset_deg)) << "joint " << j.joint;
    } else {
      EXPECT_FALSE(j.reason.empty()) << "joint " << j.joint;
    }
  }
}

struct FaultCase {
  plant::FaultKind kind;
  int joint;
  double magnitude;
};

TEST(CalibrationAcceptance, FaultsGiveNonConvergedVerdict) {
  REQUIRE_OPTIMISED_BUILD();
  const FaultCase cases[] = {
      {plant::FaultKind::kSensorStuck, 0, 0.0},  {plant::FaultKind::kSensorStuck, 1, 0.0},
      {plant::FaultKind::kTendonBreak, 0, 0.0},  {plant::FaultKind::kTendonBreak, 1, 0.0},
      {plant::FaultKind::kMotorTorque, 0, 0.95}, {plant::FaultKind::kMotorTorque, 1, 0.95}};
  for (const FaultCase& c : cases) {
    plant::SimulatedHand hand(plant::load_device("two-link"), 5);
    plant::FaultSpec f;
    f.kind = c.kind;
    f.joint = c.joint;
    f.magnitude = c.magnitude;
    f.onset_s = 0.0;
    hand.inject(f);
    const CalibrationResult r = calibrate(hand, options_for(Method::kDefault));
    const JointResult& j = r.joints[static_cast<std::size_t>(c.joint)];
    EXPECT_NE(j.status, JointStatus::kConverged)
        << plant::to_string(c.kind) << " on joint " << c.joint + 1 << " (seed 5)";
    EXPECT_FALSE(j.reason.empty());
    EXPECT_EQ(r.status, "failed");
  }
}

/// The unit at the heavy corner of the model's tolerances: every link heavier, every motor
/// weaker, every friction higher and every sensor offset larger by the full tolerance. What
/// makes a joint lag furthest while it is tracked without a gravity model (gravity over a
/// stiffness set from the nominal torque; the offset moves the excited range towards the
/// horizontal).
plant::DeviceModel heavy_corner_unit(const char* device) {
  plant::DeviceModel unit = plant::load_device(device);
  const plant::ManufacturingTolerances& t = unit.tolerances;
  for (plant::JointTruth& j : unit.joints) {
    j.sensor.offset_deg += t.sensor_offset_deg;
    j.link.mass_kg *= 1.0 + t.mass_relative;
    j.link.inertia_kg_m2 *= 1.0 + t.mass_relative;
    j.friction.coulomb_n_m *= 1.0 + t.friction_relative;
    j.friction.viscous_n_m_s_per_rad *= 1.0 + t.friction_relative;
    j.motor.coulomb_friction_n_m *= 1.0 + t.friction_relative;
    j.motor.viscous_friction_n_m_s_per_rad *= 1.0 + t.friction_relative;
    j.motor.torque_constant_n_m_per_a *= 1.0 - t.torque_constant_relative;
  }
  return unit;
}

// A healthy unit anywhere inside the tolerances passes every self-test: the heavy corner of the
// box converges on every observable joint of both models (the tracking limit once sat at the
// healthy lag of the heaviest joints and failed 1 two-link unit in 600, every cycle).
TEST(CalibrationAcceptance, HeavyCornerUnitPassesTheSelfTest) {
  REQUIRE_OPTIMISED_BUILD();
  for (const char* device : {"two-link", "six-dof"}) {
    for (const std::uint64_t seed : {1U, 2U}) {
      plant::SimulatedHand hand(heavy_corner_unit(device), seed);
      const CalibrationResult r = calibrate(hand, options_for(Method::kDefault));
      for (const JointResult& j : r.joints) {
        if (j.status == JointStatus::kUnobservable) continue;
        EXPECT_EQ(j.status, JointStatus::kConverged)
            << device << " joint " << j.joint << " seed " << seed << ": " << j.reason;
      }
    }
  }
}

// The backlash probe: 0.3 deg of free play in one joint's transmission must raise that
// joint's reversal distortion well above its healthy value on the same seed (measured: about 2x
// on joint 1 and 3x on joint 2, seeds 1-3) and leave the other joint's where it was. Seeds 11 and
// 12 were not used to choose the probe's settings.
TEST(CalibrationAcceptance, BacklashProbeRisesWithTendonSlack) {
  REQUIRE_OPTIMISED_BUILD();
  for (const std::uint64_t seed : {11U, 12U}) {
    const CalibrationResult healthy = run("two-link", Method::kDefault, seed);
    ASSERT_EQ(healthy.joints.size(), 2U);
    for (const JointResult& j : healthy.joints) {
      EXPECT_TRUE(std::isfinite(j.reversal_distortion) && j.reversal_distortion > 0.0)
          << "joint " << j.joint << " seed " << seed;
    }
    for (int joint = 0; joint < 2; ++joint) {
      plant::SimulatedHand hand(plant::load_device("two-link"), seed);
      plant::FaultSpec f;
      f.kind = plant::FaultKind::kTendonSlack;
      f.joint = joint;
      f.magnitude = 0.3;
      hand.inject(f);
      const CalibrationResult faulty = calibrate(hand, options_for(Method::kDefault));
      const auto u = static_cast<std::size_t>(joint);
      const auto other = static_cast<std::size_t>(1 - joint);
      EXPECT_EQ(faulty.joints[u].status, JointStatus::kConverged) << "slack is not a self-test "
                                                                     "failure";
      EXPECT_GT(faulty.joints[u].reversal_distortion, 1.5 * healthy.joints[u].reversal_distortion)
          << "joint " << joint + 1 << " seed " << seed;
      EXPECT_NEAR(faulty.joints[other].reversal_distortion,
                  healthy.joints[other].reversal_distortion,
                  0.05 * healthy.joints[other].reversal_distortion)
          << "joint " << joint + 1 << " seed " << seed;
    }
  }
  const CalibrationResult paper = run("two-link", Method::kPaper, 11);
  for (const JointResult& j : paper.joints) EXPECT_TRUE(std::isnan(j.reversal_distortion));
}

}  // namespace
}  // namespace gravitas::estimator
