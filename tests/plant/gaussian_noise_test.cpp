// The sensors' Gaussian generator: distribution (moments, tails, Kolmogorov-Smirnov against the
// normal CDF) over seeded runs, and determinism.
#include "plant/gaussian_noise.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace gravitas::plant {
namespace {

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

class GaussianNoiseDistribution : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(GaussianNoiseDistribution, MomentsTailsAndShapeAreNormal) {
  const std::uint64_t seed = GetParam();
  SCOPED_TRACE("seed " + std::to_string(seed));
  GaussianNoise noise(seed);
  constexpr std::size_t kSamples = 1 << 20;
  std::vector<double> x(kSamples);
  double sum = 0.0;
  double sum2 = 0.0;
  double sum3 = 0.0;
  double sum4 = 0.0;
  std::size_t beyond_2 = 0;
  std::size_t beyond_tail_start = 0;  // the ziggurat's base layer: |x| > 3.654
  for (double& v : x) {
    v = noise();
    ASSERT_TRUE(std::isfinite(v));
    sum += v;
    sum2 += v * v;
    sum3 += v * v * v;
    sum4 += v * v * v * v;
    if (std::abs(v) > 2.0) ++beyond_2;
    if (std::abs(v) > 3.6541528853610088) ++beyond_tail_start;
  }
  const auto n = static_cast<double>(kSamples);
  const double mean = sum / n;
  const double variance = sum2 / n - mean * mean;
  // Bounds at about 5 standard errors of each statistic for n = 2^20.
  EXPECT_LT(std::abs(mean), 5.0 / std::sqrt(n));
  EXPECT_LT(std::abs(variance - 1.0), 5.0 * std::sqrt(2.0 / n));
  EXPECT_LT(std::abs(sum3 / n), 5.0 * std::sqrt(15.0 / n));
  EXPECT_LT(std::abs(sum4 / n - 3.0), 5.0 * std::sqrt(96.0 / n));
  const auto expect_fraction = [&](std::size_t count, double p, const char* what) {
    const double sigma = std::sqrt(p * (1.0 - p) / n);
    EXPECT_LT(std::abs(static_cast<double>(count) / n - p), 5.0 * sigma) << what;
  };
  expect_fraction(beyond_2, 2.0 * normal_cdf(-2.0), "|x| > 2");
  expect_fraction(beyond_tail_start, 2.0 * normal_cdf(-3.6541528853610088), "|x| > 3.654");
  // Kolmogorov-Smirnov: the 0.1 % critical value of sqrt(n) D is 1.95.
  std::sort(x.begin(), x.end());
  double d = 0.0;
  for (std::size_t i = 0; i < kSamples; ++i) {
    const double f = normal_cdf(x[i]);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  EXPECT_LT(std::sqrt(n) * d, 1.95) << "KS distance " << d;
}

INSTANTIATE_TEST_SUITE_P(Seeds, GaussianNoiseDistribution, ::testing::Values(1, 2, 3, 1234567));

TEST(GaussianNoise, SameSeedSameStreamOtherSeedOtherStream) {
  GaussianNoise a(42);
  GaussianNoise b(42);
  GaussianNoise c(43);
  int differ = 0;
  for (int i = 0; i < 10000; ++i) {
    const double va = a();
    EXPECT_EQ(va, b());
    differ += va != c() ? 1 : 0;
  }
  EXPECT_EQ(differ, 10000);
}

TEST(GaussianNoise, StreamIsFixedByTheSeed) {
  // std::mt19937_64's output is fixed by the C++ standard and the transformation is ours: these
  // values do not depend on the C++ library (std::normal_distribution's do). A change of the
  // generator shows here first.
  GaussianNoise noise(1);
  std::vector<double> first(4);
  for (double& v : first) v = noise();
  const std::vector<double> expected{-1.246757561080017, -1.3837128040079678, -0.13278808912487242,
                                     -1.3805999794030053};
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(first[i], expected[i]) << i;
}

}  // namespace
}  // namespace gravitas::plant
