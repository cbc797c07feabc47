// NormalEquations on synthetic data with a known answer: exact recovery without noise, 95 %
// intervals (cluster-robust covariance, Student t over the blocks) that cover the truth at about
// the nominal rate with noise, the rank-revealing solve on collinear columns, and the documented
// refusals.
#include "estimator/least_squares.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>

namespace gravitas::estimator {
namespace {

constexpr int kColumns = 4;
constexpr int kBlocks = 40;
constexpr int kRowsPerBlock = 50;

// y = x . beta + noise, with x = [1, u, u^2, v] for u, v uniform in [-1, 1]: columns of
// different scale and correlation, as the calibration's fits have.
struct Problem {
  Eigen::VectorXd beta{kColumns};
  NormalEquations equations{kColumns, kBlocks};
};

Problem make_problem(std::uint64_t seed, double noise_sd) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_sd > 0.0 ? noise_sd : 1.0);
  Problem p;
  for (int c = 0; c < kColumns; ++c) p.beta(c) = 10.0 * uniform(rng);
  Eigen::VectorXd x(kColumns);
  for (int b = 0; b < kBlocks; ++b) {
    for (int r = 0; r < kRowsPerBlock; ++r) {
      const double u = uniform(rng);
      x << 1.0, u, u * u, uniform(rng);
      const double e = noise_sd > 0.0 ? noise(rng) : 0.0;
      p.equations.add(x, x.dot(p.beta) + e, b);
    }
  }
  return p;
}

TEST(LeastSquares, RecoversExactParametersWithoutNoise) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const Problem p = make_problem(seed, 0.0);
    const LinearFit fit = p.equations.solve();
    ASSERT_TRUE(fit.ok) << "seed " << seed;
    EXPECT_EQ(fit.rank, kColumns) << "seed " << seed;
    EXPECT_EQ(fit.rows, kBlocks * kRowsPerBlock) << "seed " << seed;
    EXPECT_EQ(fit.blocks, kBlocks) << "seed " << seed;
    EXPECT_TRUE(fit.unidentifiable.empty()) << "seed " << seed;
    for (int c = 0; c < kColumns; ++c) {
      EXPECT_NEAR(fit.parameters(c), p.beta(c), 1e-9 * p.beta.cwiseAbs().maxCoeff())
          << "seed " << seed << " column " << c;
    }
    // rss is formed from the normal equations (y'y - 2 b'X'y + b'X'Xb): zero up to the
    // cancellation of terms of the size of y'y.
    EXPECT_LT(fit.rss, 1e-9 * kBlocks * kRowsPerBlock * p.beta.squaredNorm()) << "seed " << seed;
  }
}

TEST(LeastSquares, IntervalsCoverTheTruthAtTheNominalRate) {
  constexpr int kSeeds = 400;
  const double t = student_t_975(kBlocks - 1);
  int covered[kColumns] = {0, 0, 0, 0};
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Problem p = make_problem(seed, 0.5);
    const LinearFit fit = p.equations.solve();
    ASSERT_TRUE(fit.ok) << "seed " << seed;
    for (int c = 0; c < kColumns; ++c) {
      const double half = t * std::sqrt(fit.covariance(c, c));
      ASSERT_GT(half, 0.0) << "seed " << seed << " column " << c;
      if (std::abs(fit.parameters(c) - p.beta(c)) <= half) ++covered[c];
    }
  }
  // 400 seeds: the binomial standard deviation of a 95 % rate is 1.1 %; 90-99 % is more than
  // four of them either way, and a covariance off by a factor of two (or a normal quantile
  // where t belongs, at 39 degrees of freedom 2 % low) would show.
  std::printf("%d seeds: covered %d, %d, %d, %d\n", kSeeds, covered[0], covered[1], covered[2],
              covered[3]);
  for (int c = 0; c < kColumns; ++c) {
    const double rate = static_cast<double>(covered[c]) / kSeeds;
    EXPECT_GT(rate, 0.90) << "column " << c << " covered in " << covered[c] << " of " << kSeeds;
    EXPECT_LT(rate, 0.99) << "column " << c << " covered in " << covered[c] << " of " << kSeeds;
  }
}

TEST(LeastSquares, CollinearColumnsAreReportedNotInvented) {
  // Column 2 repeats column 1: only their sum is identifiable.
  NormalEquations ne(3, 2);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd x(3);
  for (int r = 0; r < 200; ++r) {
    const double u = uniform(rng);
    x << 1.0, u, u;
    ne.add(x, 2.0 + 3.0 * u, r % 2);
  }
  const LinearFit fit = ne.solve();
  ASSERT_TRUE(fit.ok);
  EXPECT_EQ(fit.rank, 2);
  ASSERT_EQ(fit.unidentifiable.size(), 2u);
  EXPECT_EQ(fit.unidentifiable[0], 1);
  EXPECT_EQ(fit.unidentifiable[1], 2);
  EXPECT_NEAR(fit.parameters(0), 2.0, 1e-9);
  // The minimum-norm split of the identifiable sum.
  EXPECT_NEAR(fit.parameters(1) + fit.parameters(2), 3.0, 1e-9);
  EXPECT_NEAR(fit.parameters(1), fit.parameters(2), 1e-9);
}

TEST(LeastSquares, DegenerateInputsAreRefused) {
  EXPECT_THROW(NormalEquations(0, 1), std::invalid_argument);
  EXPECT_THROW(NormalEquations(3, 0), std::invalid_argument);
  // No rows: nothing to solve.
  const LinearFit empty = NormalEquations(3, 2).solve();
  EXPECT_FALSE(empty.ok);
  EXPECT_EQ(empty.rows, 0);
  // Non-finite data gives no fit rather than a NaN answer marked ok.
  NormalEquations ne(2, 2);
  Eigen::VectorXd x(2);
  for (int r = 0; r < 20; ++r) {
    x << 1.0, r;
    ne.add(x, r == 7 ? std::numeric_limits<double>::quiet_NaN() : 1.0, r % 2);
  }
  EXPECT_FALSE(ne.solve().ok);
}

// A row for a block the equations were not built with is a bug in the caller: it aborts with
// the invariant named instead of landing, clamped, in another block's covariance.
TEST(LeastSquaresDeathTest, ARowOutsideTheBlocksIsABug) {
  Eigen::VectorXd x(2);
  x << 1.0, 2.0;
  EXPECT_DEATH(NormalEquations(2, 3).add(x, 1.0, 3), "internal invariant");
  EXPECT_DEATH(NormalEquations(2, 3).add(x, 1.0, -1), "internal invariant");
}

TEST(LeastSquares, StudentQuantilesMatchTheTable) {
  // Exact two-sided 95 % quantiles (to the table's three decimals, and beyond 30 within 0.2 %).
  EXPECT_DOUBLE_EQ(student_t_975(1), 12.706);
  EXPECT_DOUBLE_EQ(student_t_975(2), 4.303);
  EXPECT_DOUBLE_EQ(student_t_975(10), 2.228);
  EXPECT_DOUBLE_EQ(student_t_975(30), 2.042);
  for (const auto& [dof, exact] : {std::pair{40, 2.0211}, std::pair{60, 2.0003},
                                   std::pair{120, 1.9799}, std::pair{100000, 1.9600}}) {
    EXPECT_NEAR(student_t_975(dof), exact, 2e-3 * exact) << dof << " degrees of freedom";
  }
  for (int dof = 1; dof < 200; ++dof) {
    EXPECT_GT(student_t_975(dof), student_t_975(dof + 1)) << dof << " degrees of freedom";
  }
}

}  // namespace
}  // namespace gravitas::estimator
