// Calibration of the offsets' 95 % intervals on the real simulator: over seeded units (units
// varied) each interval must hold the true offset often enough and must not be much wider than
// the offset's actual error. Release builds only (a hundred full calibrations).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>

#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "tests/estimator/optimised_build.hpp"

namespace gravitas::estimator {
namespace {

// Seeds 601-700: outside 101-600, the seeds the interval method was measured on.
constexpr std::uint64_t kFirstSeed = 601;
constexpr int kTrials = 100;

// Measured over two-link seeds 101-600 (tests/bench/interval_coverage.py): beta1 covered in
// 97.4 %, beta2 in 99.6 %, mean half-widths 3.96 and 3.50 times the RMS error. With p = 0.974 the
// count of 100 has a binomial standard deviation of 1.6, so at least 90 is 4.6 of them below the
// mean: a false failure is very unlikely, while the statistical half-width alone (74 % and 90 %
// over 101-600) fails it. Half the up/down split (8.1 and 11.8 times) fails the width bound of
// 5 times, which leaves room for the RMS error's own sampling error over 100 seeds (about 7 %).
constexpr int kMinCovered = 90;
constexpr double kMaxHalfWidthOverRms = 5.0;

TEST(IntervalCoverage, OffsetIntervalsCoverTheTruthWithoutExcessWidth) {
  REQUIRE_OPTIMISED_BUILD();
  int covered[2] = {0, 0};
  double squared_error[2] = {0.0, 0.0};
  double half_width[2] = {0.0, 0.0};
  int counted[2] = {0, 0};
  for (std::uint64_t seed = kFirstSeed; seed < kFirstSeed + kTrials; ++seed) {
    plant::SimulatedHand hand(plant::load_device("two-link"), seed);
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
    EXPECT_LE(ratio, kMaxHalfWidthOverRms)
        << "beta" << i + 1 << " mean half-width " << ratio << " times the RMS error " << rms
        << " deg (seeds " << kFirstSeed << ".." << kFirstSeed + kTrials - 1 << ")";
  }
}

}  // namespace
}  // namespace gravitas::estimator
