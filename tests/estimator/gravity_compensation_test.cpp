// The gravity-compensation model a calibration yields, against the simulator's own rigid-body
// gravity (an independent implementation: plant/rigid_body_dynamics), over seeded random poses
// inside the joint limits. Full calibrations need an optimised build; the input checks run
// everywhere.
#include "estimator/gravity_compensation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "tests/estimator/optimised_build.hpp"
#include "tests/plant/test_support.hpp"

namespace gravitas::estimator {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;

struct Comparison {
  double worst_error_n_m = 0.0;  ///< over all poses and joints
  double largest_torque_n_m = 0.0;
};

// Calibrates `device` with `seed`, then compares the holding torque from sensor readings with the
// plant's true gravity torque at `poses` random sensor readings inside the limits.
Comparison compare(const char* device, std::uint64_t seed, int poses) {
  const plant::DeviceModel truth = plant::load_device(device);
  plant::SimulatedHand hand(truth, seed);
  const CalibrationResult result = calibrate(hand, options_for(Method::kDefault));
  const GravityCompensationModel model = make_gravity_compensation(truth.description, result);
  GravityCompensationData data;
  const plant::ChainModel chain = plant::test::chain_of(truth);
  const int n = truth.description.joint_count();
  std::mt19937_64 rng(seed);
  Comparison out;
  plant::JointVector position_v(n), theta_rad(n), torque(n);
  for (int p = 0; p < poses; ++p) {
    for (int j = 0; j < n; ++j) {
      const auto& jd = truth.description.joints[static_cast<std::size_t>(j)];
      std::uniform_real_distribution<double> within(jd.limit_min_v, jd.limit_max_v);
      position_v(j) = within(rng);
      theta_rad(j) = (hand.true_gain_deg_per_v(j) * position_v(j) + hand.true_offset_deg(j)) * kRad;
    }
    holding_torque(model, data, position_v, torque);
    const plant::JointVector expected =
        plant::test::to_drive_torque(truth, plant::test::gravity_torque(chain, theta_rad));
    out.worst_error_n_m = std::max(out.worst_error_n_m, (torque - expected).cwiseAbs().maxCoeff());
    out.largest_torque_n_m = std::max(out.largest_torque_n_m, expected.cwiseAbs().maxCoeff());
  }
  return out;
}

TEST(GravityCompensation, TwoLinkMatchesThePlantsGravity) {
  REQUIRE_OPTIMISED_BUILD();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Comparison c = compare("two-link", seed, 500);
    ASSERT_GT(c.largest_torque_n_m, 0.0);
    std::printf("two-link seed %d: worst error %.3g N m, %.4f %% of the largest %.4f N m\n",
                static_cast<int>(seed), c.worst_error_n_m,
                100.0 * c.worst_error_n_m / c.largest_torque_n_m, c.largest_torque_n_m);
    // The gains, offsets and first moments are each within a few hundredths of a percent (or of
    // a degree); 0.2 % of the largest holding torque leaves room above that, and far below what
    // a wrong sign, frame or term would give (tens of percent).
    EXPECT_LT(c.worst_error_n_m, 2e-3 * c.largest_torque_n_m)
        << "seed " << seed << ": worst " << c.worst_error_n_m << " N m of " << c.largest_torque_n_m;
  }
}

TEST(GravityCompensation, SixDofMatchesThePlantsGravity) {
  REQUIRE_OPTIMISED_BUILD();
  const Comparison c = compare("six-dof", 1, 500);
  ASSERT_GT(c.largest_torque_n_m, 0.0);
  std::printf("six-dof seed 1: worst error %.3g N m, %.4f %% of the largest %.4f N m\n",
              c.worst_error_n_m, 100.0 * c.worst_error_n_m / c.largest_torque_n_m,
              c.largest_torque_n_m);
  EXPECT_LT(c.worst_error_n_m, 2e-3 * c.largest_torque_n_m)
      << "seed 1: worst " << c.worst_error_n_m << " N m of " << c.largest_torque_n_m;
}

// A converged two-link result (gain -7.6 deg/V, offset 10 deg on both joints) whose gravity
// terms follow the device's structure, each with the first moment `moment_kg_m`.
CalibrationResult converged_two_link(const plant::DeviceDescription& description,
                                     double moment_kg_m) {
  CalibrationResult r;
  r.device = "two-link";
  for (int j = 1; j <= 2; ++j) {
    JointResult jr;
    jr.joint = j;
    jr.status = JointStatus::kConverged;
    jr.gain_deg_per_v = -7.6;
    jr.offset_deg = 10.0;
    r.joints.push_back(jr);
  }
  const ChainModel chain = make_chain_model(description);
  for (int c = 0; c < chain.terms; ++c) {
    const auto uc = static_cast<std::size_t>(c);
    GravityTerm t;
    t.joint = chain.term_joint[uc] + 1;
    t.direction = {chain.term_direction[uc].x(), chain.term_direction[uc].y(),
                   chain.term_direction[uc].z()};
    t.first_moment_kg_m = moment_kg_m;
    r.gravity_model.push_back(t);
  }
  return r;
}

TEST(GravityCompensation, RefusesResultsItCannotUse) {
  const plant::DeviceModel truth = plant::load_device("two-link");
  const CalibrationResult good = converged_two_link(truth.description, 0.01);
  ASSERT_EQ(good.gravity_model.size(), 2U);
  EXPECT_NO_THROW((void)make_gravity_compensation(truth.description, good));

  const auto message = [&](const CalibrationResult& r) {
    try {
      (void)make_gravity_compensation(truth.description, r);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CalibrationResult failed = good;
  failed.joints[1].status = JointStatus::kNotConverged;
  EXPECT_NE(message(failed).find("joint 2"), std::string::npos) << message(failed);
  CalibrationResult no_model = good;
  no_model.gravity_model.clear();
  EXPECT_NE(message(no_model).find("gravity terms"), std::string::npos) << message(no_model);
  CalibrationResult wrong_term = good;
  wrong_term.gravity_model[1].direction = {0.0, 0.0, 1.0};
  EXPECT_NE(message(wrong_term).find("term 2"), std::string::npos) << message(wrong_term);
  CalibrationResult too_few = good;
  too_few.joints.pop_back();
  EXPECT_NE(message(too_few).find("joints"), std::string::npos) << message(too_few);
}

TEST(GravityCompensation, NegativeGainFlipsTheDriveSign) {
  const plant::DeviceModel truth = plant::load_device("two-link");
  CalibrationResult negative = converged_two_link(truth.description, 0.02);
  CalibrationResult positive = negative;
  for (auto& j : positive.joints) {
    j.gain_deg_per_v = -j.gain_deg_per_v;
  }
  GravityCompensationData data;
  plant::JointVector q(2), tau_negative(2), tau_positive(2);
  q << 1.5, -2.0;
  // The same joint angles read through sensors of opposite sign: the torque towards +theta is the
  // same, towards +q it flips.
  plant::JointVector q_flipped = -q;
  holding_torque(make_gravity_compensation(truth.description, negative), data, q, tau_negative);
  holding_torque(make_gravity_compensation(truth.description, positive), data, q_flipped,
                 tau_positive);
  EXPECT_GT(tau_negative.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(tau_negative(0), -tau_positive(0), 1e-12);
  EXPECT_NEAR(tau_negative(1), -tau_positive(1), 1e-12);
}

}  // namespace
}  // namespace gravitas::estimator
