// The units' scatter of spreads, recovered from simulated units whose variances are known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "daemon/harness/signature_measurement.hpp"

namespace gravitas::daemon::harness {
namespace {

/// `units` units of `cycles` Gaussian cycles each; unit variances scaled-inverse-chi-squared
/// with `nu` degrees of freedom about 1 (infinite: all 1).
std::vector<std::pair<double, double>> simulated_units(std::uint64_t seed, int units, int cycles,
                                                       double nu) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<std::pair<double, double>> out;
  for (int u = 0; u < units; ++u) {
    double sigma = 1.0;
    if (std::isfinite(nu)) {
      std::chi_squared_distribution<double> chi2(nu);
      sigma = std::sqrt(nu / chi2(rng));
    }
    double sum = 0, sum2 = 0;
    for (int c = 0; c < cycles; ++c) {
      const double x = sigma * noise(rng);
      sum += x;
      sum2 += x * x;
    }
    out.emplace_back((sum2 - sum * sum / cycles) / (cycles - 1), cycles - 1);
  }
  return out;
}

// Over many simulated measurements of 200 units of 20 cycles, the median estimate is near the
// truth (the estimate of a variance's variance is itself noisy, so one measurement is not).
TEST(UnitScaleDof, RecoversTheUnitsScatter) {
  for (const double nu : {5.0, 8.0, 20.0}) {
    std::vector<double> estimates;
    for (std::uint64_t seed = 1; seed <= 41; ++seed) {
      estimates.push_back(unit_scale_dof(simulated_units(seed, 200, 20, nu)));
    }
    std::sort(estimates.begin(), estimates.end());
    const double median = estimates[estimates.size() / 2];
    EXPECT_GT(median, nu / 1.5) << "nu " << nu << ", seeds 1-41";
    EXPECT_LT(median, nu * 1.5) << "nu " << nu << ", seeds 1-41";
  }
}

// Units that do not differ read as (nearly always) not differing measurably: infinite, or
// far above any scatter that would matter to the detectors.
TEST(UnitScaleDof, HomogeneousUnitsReadAsNotDiffering) {
  int small = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const double nu = unit_scale_dof(simulated_units(seed, 40, 20, INFINITY));
    if (nu < 30.0) ++small;
  }
  EXPECT_LE(small, 4) << "of 40 seeds (1-40)";
}

TEST(UnitScaleDof, TooFewUnitsSayNothing) {
  EXPECT_TRUE(std::isinf(unit_scale_dof({{1.0, 9.0}, {2.0, 9.0}})));
  EXPECT_TRUE(std::isinf(unit_scale_dof({})));
}

}  // namespace
}  // namespace gravitas::daemon::harness

namespace gravitas::daemon::harness {
namespace {

// Units whose Coulomb and viscous estimates trade off along c + w v = const (one sweep speed),
// each unit with its own friction level: the pooled within-unit estimate recovers w whatever
// the units' levels, and a viscous term that never varies gives 0.
TEST(FrictionSpeed, RecoversTheSpeedAtWhichTheSumIsKnown) {
  for (const std::uint64_t seed : {11U, 12U, 13U}) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    const double w = 0.4 + 0.3 * static_cast<double>(seed % 5);
    std::vector<std::vector<std::pair<double, double>>> groups;
    for (int u = 0; u < 30; ++u) {
      const double level = 0.05 + 0.01 * noise(rng);  // the unit's own friction at speed w
      groups.emplace_back();
      for (int c = 0; c < 20; ++c) {
        const double v = 0.02 + 3e-4 * noise(rng);
        const double c_level = level - w * v + 2e-6 * noise(rng);
        groups.back().emplace_back(c_level, v);
      }
    }
    EXPECT_NEAR(friction_speed(groups), w, 0.01 * w) << "seed " << seed;
  }
  const std::vector<std::vector<std::pair<double, double>>> constant{{{0.1, 0.02}, {0.2, 0.02}}};
  EXPECT_EQ(friction_speed(constant), 0.0);
}

}  // namespace
}  // namespace gravitas::daemon::harness
