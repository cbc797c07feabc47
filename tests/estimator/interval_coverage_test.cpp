// Calibration of the 95 % intervals on the real simulator: over manufactured units (each seed its
// own unit, as gravitasd and the harness run) each gain and offset interval must hold the truth
// often enough without being wider than a few RMS errors. Release builds only (a hundred full
// calibrations).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "estimator/calibration.hpp"
#include "estimator/interval_prior.hpp"
#include "estimator/least_squares.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/unit_variation.hpp"
#include "tests/estimator/optimised_build.hpp"

namespace gravitas::estimator {
namespace {

// Seeds 601-700: outside the units the model's interval prior was measured on (1001-1500,
// estimator/measured_interval_prior.cpp) and the units its coverage is documented on (101-600).
constexpr std::uint64_t kFirstSeed = 601;
constexpr int kTrials = 100;

// Measured on units 101-600 (tests/bench/interval_coverage.py): alpha1 98.0 % at 2.17 times the
// RMS error, alpha2 96.0 % at 2.16, beta1 97.8 % at 2.04, beta2 100 % at 2.06 (its error is
// mostly a bias common to the units); on these seeds 95-99 % at 1.96-2.18. At least 88 of 100
// leaves room for the binomial spread of a 95 % rate (2.2); at most 2.6 times the RMS error
// for the half-width (the wanted 2.5 plus the RMS error's own spread over 100 units, 7 %).
// Without the second-pose sweep (the torque constants' tolerance left in the offsets) beta1
// and beta2 were covered in 5.4 and 12.2 %.
constexpr int kMinCovered = 88;
constexpr double kMaxHalfWidthOverRms = 2.6;

TEST(IntervalCoverage, IntervalsCoverTheTruthOnManufacturedUnitsAtAFewRmsErrors) {
  REQUIRE_OPTIMISED_BUILD();
  // [joint][0: gain, 1: offset]
  int covered[2][2] = {};
  double squared_error[2][2] = {};
  double half_width[2][2] = {};
  int counted = 0;
  const plant::DeviceModel nominal = plant::load_device("two-link");
  for (std::uint64_t seed = kFirstSeed; seed < kFirstSeed + kTrials; ++seed, ++counted) {
    plant::SimulatedHand hand(plant::manufacture_unit(nominal, seed), seed);
    const CalibrationResult r = calibrate(hand, options_for(Method::kDefault));
    ASSERT_EQ(r.joints.size(), 2u) << "seed " << seed;
    for (const auto& j : r.joints) {
      const auto i = static_cast<std::size_t>(j.joint - 1);
      ASSERT_EQ(j.status, JointStatus::kConverged) << "seed " << seed << ": " << j.reason;
      const Interval* intervals[2] = {&j.gain_ci95_deg_per_v, &j.offset_ci95_deg};
      const double estimate[2] = {j.gain_deg_per_v, j.offset_deg};
      const double truth[2] = {hand.true_gain_deg_per_v(j.joint - 1),
                               hand.true_offset_deg(j.joint - 1)};
      for (std::size_t p = 0; p < 2; ++p) {
        const Interval& ci = *intervals[p];
        ASSERT_TRUE(std::isfinite(ci[0]) && std::isfinite(ci[1]))
            << "seed " << seed << " joint " << j.joint << " parameter " << p;
        if (ci[0] <= truth[p] && truth[p] <= ci[1]) ++covered[i][p];
        squared_error[i][p] += (estimate[p] - truth[p]) * (estimate[p] - truth[p]);
        half_width[i][p] += 0.5 * (ci[1] - ci[0]);
      }
    }
  }
  for (std::size_t i = 0; i < 2; ++i) {
    for (std::size_t p = 0; p < 2; ++p) {
      const std::string name = std::string(p == 0 ? "alpha" : "beta") + std::to_string(i + 1);
      const double rms = std::sqrt(squared_error[i][p] / counted);
      const double ratio = half_width[i][p] / counted / rms;
      EXPECT_GE(covered[i][p], kMinCovered)
          << name << " covered in " << covered[i][p] << " of " << counted << " (seeds "
          << kFirstSeed << ".." << kFirstSeed + kTrials - 1 << ")";
      EXPECT_LE(ratio, kMaxHalfWidthOverRms)
          << name << ": mean half-width " << ratio << " times the RMS error (seeds " << kFirstSeed
          << ".." << kFirstSeed + kTrials - 1 << ")";
      RecordProperty(name + "_half_width_over_rms", std::to_string(ratio));
    }
  }
}

// The wiring: the shipped prior is pooled in by default, the run's own interval (t over its
// blocks) is what a model without one gets, and the run's standard errors are reported either
// way.
TEST(IntervalCoverage, ThePriorIsPooledInAndTheRunsOwnErrorIsReported) {
  REQUIRE_OPTIMISED_BUILD();
  const plant::DeviceModel model = plant::load_device("two-link");
  CalibrationOptions own = options_for(Method::kDefault);
  own.batch.measured_interval_prior = false;
  plant::SimulatedHand pooled_hand(model, 3);
  plant::SimulatedHand own_hand(model, 3);
  const CalibrationResult pooled = calibrate(pooled_hand, options_for(Method::kDefault));
  const CalibrationResult alone = calibrate(own_hand, own);
  const MeasuredIntervalPrior* prior = measured_interval_prior("two-link", 2);
  ASSERT_NE(prior, nullptr);
  for (std::size_t u = 0; u < 2; ++u) {
    const JointResult& p = pooled.joints[u];
    const JointResult& a = alone.joints[u];
    ASSERT_EQ(p.status, JointStatus::kConverged) << p.reason;
    EXPECT_EQ(p.gain_deg_per_v, a.gain_deg_per_v);  // the prior changes intervals only
    EXPECT_EQ(p.gain_se_deg_per_v, a.gain_se_deg_per_v);
    ASSERT_GE(a.gain_se_dof, 1);
    ASSERT_GE(a.offset_se_dof, 1);
    const double own_half = 0.5 * (a.gain_ci95_deg_per_v[1] - a.gain_ci95_deg_per_v[0]);
    EXPECT_NEAR(own_half, student_t_975(a.gain_se_dof) * a.gain_se_deg_per_v, 1e-12);
    const double scale = std::abs(p.gain_deg_per_v);
    const double pooled_half = 0.5 * (p.gain_ci95_deg_per_v[1] - p.gain_ci95_deg_per_v[0]);
    EXPECT_NEAR(pooled_half,
                scale * pooled_half_width(p.gain_se_deg_per_v / scale, p.gain_se_dof,
                                          prior->joints[u].gain.error_sd,
                                          prior->joints[u].gain.se_scale, prior->prior_dof),
                1e-12);
    const double offset_half = 0.5 * (p.offset_ci95_deg[1] - p.offset_ci95_deg[0]);
    EXPECT_NEAR(
        offset_half,
        pooled_half_width(p.offset_se_deg, p.offset_se_dof, prior->joints[u].offset.error_sd,
                          prior->joints[u].offset.se_scale, prior->prior_dof),
        1e-12);
    EXPECT_TRUE(std::isfinite(a.offset_ci95_deg[0]) && std::isfinite(a.offset_ci95_deg[1]));
  }
}

}  // namespace
}  // namespace gravitas::estimator
