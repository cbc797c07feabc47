// The pooled interval (estimator/interval_prior.hpp) against its equations and, on synthetic
// draws whose error scale is known, against the coverage it promises; the shipped table's entries
// are usable (positive scales) for every observable joint of the models it names.
#include "estimator/interval_prior.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "estimator/least_squares.hpp"

namespace gravitas::estimator {
namespace {

TEST(PooledInterval, EqualsTheEquationsOfItsHeader) {
  // nu0 = 8, nu = 2, sigma0 = 1, c = 0.5, se = 3: s^2 = (8 + 2 * 2.25) / 10 = 1.25.
  EXPECT_NEAR(pooled_half_width(3.0, 2, 1.0, 0.5, 8), student_t_975(10) * std::sqrt(1.25), 1e-12);
  // A run whose scaled error is the prior's: the prior's scale, the pooled dof's t.
  EXPECT_NEAR(pooled_half_width(2.0, 2, 1.0, 0.5, 8), student_t_975(10), 1e-12);
}

TEST(PooledInterval, GrowsWithTheRunsErrorAndShrinksTowardsThePrior) {
  double last = 0.0;
  for (const double se : {0.0, 0.5, 1.0, 2.0, 4.0, 8.0}) {
    const double half = pooled_half_width(se, 2, 1.0, 1.0, 8);
    EXPECT_GT(half, last) << "se " << se;
    last = half;
  }
  // A run four times noisier than the model: wider than the prior's interval, narrower than its
  // own (the prior weighs 8 of 10 degrees of freedom).
  const double noisy = pooled_half_width(4.0, 2, 1.0, 1.0, 8);
  EXPECT_GT(noisy, pooled_half_width(1.0, 2, 1.0, 1.0, 8));
  EXPECT_LT(noisy, student_t_975(2) * 4.0);
}

// Errors drawn with the scale sigma, the run's standard error from nu degrees of freedom about
// the same sigma (each run's s^2 ~ sigma^2 chi^2_nu / nu), the prior the true scale: the pooled
// interval covers at least its 95 %, and a little more (97.1 % over 200,000 draws): t with
// nu0 + nu degrees of freedom allows for more scatter in s than the pooled s has when the prior
// is exact. Seeds 1-20, 20,000 draws each (binomial sd 0.12 %).
TEST(PooledInterval, CoversNearNinetyFivePercentWhenThePriorIsTheTrueScale) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    const double sigma = 0.3;
    const int nu = 2;
    int covered = 0;
    const int draws = 20000;
    for (int i = 0; i < draws; ++i) {
      const double error = sigma * normal(rng);
      double chi2 = 0.0;
      for (int k = 0; k < nu; ++k) {
        const double z = normal(rng);
        chi2 += z * z;
      }
      const double se = sigma * std::sqrt(chi2 / nu);
      if (std::abs(error) <= pooled_half_width(se, nu, sigma, 1.0, 8)) ++covered;
    }
    const double rate = static_cast<double>(covered) / draws;
    EXPECT_GE(rate, 0.95) << "seed " << seed;
    EXPECT_LE(rate, 0.98) << "seed " << seed;
  }
}

TEST(MeasuredIntervalPrior, ShippedEntriesAreUsable) {
  for (const auto& [device, joints] : {std::pair{"two-link", 2}, std::pair{"six-dof", 6}}) {
    const MeasuredIntervalPrior* m = measured_interval_prior(device, joints);
    ASSERT_NE(m, nullptr) << device;
    EXPECT_EQ(m->joints.size(), static_cast<std::size_t>(joints)) << device;
    EXPECT_GE(m->prior_dof, 1) << device;
    EXPECT_GE(m->units, 100) << device;
    for (std::size_t j = 0; j < m->joints.size(); ++j) {
      for (const ParameterPrior& p : {m->joints[j].gain, m->joints[j].offset}) {
        EXPECT_GE(p.error_sd, 0.0) << device << " joint " << j + 1;
        EXPECT_GT(p.se_scale, 0.0) << device << " joint " << j + 1;
      }
    }
  }
  EXPECT_EQ(measured_interval_prior("two-link", 3), nullptr);
  EXPECT_EQ(measured_interval_prior("someone-elses-hand", 2), nullptr);
}

}  // namespace
}  // namespace gravitas::estimator
