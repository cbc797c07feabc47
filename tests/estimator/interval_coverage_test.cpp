// Calibration of the offsets' 95 % intervals on the real simulator: over manufactured units (each
// seed its own unit, as gravitasd and the harness run) each interval must hold the true offset
// often enough. Release builds only (a hundred full calibrations).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/unit_variation.hpp"
#include "tests/estimator/optimised_build.hpp"

namespace gravitas::estimator {
namespace {

// Seeds 601-700: outside 101-600, the seeds the interval method was measured on.
constexpr std::uint64_t kFirstSeed = 601;
constexpr int kTrials = 100;

// Measured over manufactured two-link units 101-300 (tests/bench/interval_coverage.py): beta1 and
// beta2 covered in 100 %; without the second-pose sweep (the torque constants' tolerance left in
// the offsets) 5.4 and 12.2 %. At least 90 of 100 leaves room for the binomial spread of a
// 97.5 % rate (1.6). The half-widths are 6-20 times the RMS error (docs/ESTIMATOR.md, "Known
// gaps"): not asserted, as no bound short of that holds today.
constexpr int kMinCovered = 90;

TEST(IntervalCoverage, OffsetIntervalsCoverTheTruthOnManufacturedUnits) {
  REQUIRE_OPTIMISED_BUILD();
  int covered[2] = {0, 0};
  double squared_error[2] = {0.0, 0.0};
  double half_width[2] = {0.0, 0.0};
  int counted[2] = {0, 0};
  const plant::DeviceModel nominal = plant::load_device("two-link");
  for (std::uint64_t seed = kFirstSeed; seed < kFirstSeed + kTrials; ++seed) {
    plant::SimulatedHand hand(plant::manufacture_unit(nominal, seed), seed);
    const CalibrationResult r = calibrate(hand, options_for(Method::kDefault));
    ASSERT_EQ(r.joints.size(), 2u) << "seed " << seed;
    for (const auto& j : r.joints) {
      const auto i = static_cast<std::size_t>(j.joint - 1);
      ASSERT_EQ(j.status, JointStatus::kConverged) << "seed " << seed << ": " << j.reason;
      ASSERT_TRUE(std::isfinite(j.offset_ci95_deg[0]) && std::isfinite(j.offset_ci95_deg[1]))
          << "seed " << seed << " joint " << j.joint;
      const double truth = hand.true_offset_deg(j.joint - 1);
      const double error = j.offset_deg - truth;
      if (j.offset_ci95_deg[0] <= truth && truth <= j.offset_ci95_deg[1]) ++covered[i];
      squared_error[i] += error * error;
      half_width[i] += 0.5 * (j.offset_ci95_deg[1] - j.offset_ci95_deg[0]);
      ++counted[i];
    }
  }
  for (std::size_t i = 0; i < 2; ++i) {
    const double rms = std::sqrt(squared_error[i] / counted[i]);
    const double ratio = half_width[i] / counted[i] / rms;
    EXPECT_GE(covered[i], kMinCovered)
        << "beta" << i + 1 << " covered in " << covered[i] << " of " << counted[i] << " (seeds "
        << kFirstSeed << ".." << kFirstSeed + kTrials - 1 << ")";
    RecordProperty("beta" + std::to_string(i + 1) + "_half_width_over_rms", std::to_string(ratio));
  }
}

}  // namespace
}  // namespace gravitas::estimator
