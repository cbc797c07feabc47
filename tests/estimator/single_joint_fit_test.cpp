// The single-joint batch fits (friction identification, the cosine refinement) on synthetic
// series with a known answer. The torque is generated from the fits' own model, on the
// central-difference derivatives the fits use; without smoothing (0 stages, which passes the
// samples through bit for bit) the noise-free answer is then exact. With white torque noise the
// 95 % intervals cover the truth at about the nominal rate; degenerate series are refused.
#include "estimator/single_joint_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include "estimator/batch_signals.hpp"
#include "estimator/least_squares.hpp"

namespace gravitas::estimator {
namespace {

constexpr double kDt = 1e-3;
constexpr double kDuration = 20.0;

struct Truth {
  double inertia = 0.0;    ///< N m s^2 per scaled unit
  double viscous = 0.0;    ///< N m s per scaled unit
  double coulomb = 0.0;    ///< N m
  double gravity[7] = {};  ///< polynomial coefficients (friction fit)
  double rate = 0.0;       ///< k of p cos(k s) + q sin(k s) (cosine fit)
  double p = 0.0, q = 0.0;
};

BatchOptions unsmoothed() {
  BatchOptions o;
  o.smoothing_stages = 0;
  return o;
}

// Two incommensurate sines: the acceleration is not proportional to the position (a single sine
// would make inertia and the linear gravity term collinear), and the speed takes every value.
std::vector<double> excitation(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
  const double p1 = phase(rng), p2 = phase(rng);
  const auto n = static_cast<std::size_t>(kDuration / kDt);
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt;
    s[i] = 0.6 * std::sin(2.0 * std::numbers::pi * t / 4.0 + p1) +
           0.2 * std::sin(2.0 * std::numbers::pi * t / 1.3 + p2);
  }
  return s;
}

enum class Gravity { kPolynomial, kCosine };

JointSeries make_series(const Truth& truth, Gravity gravity, std::uint64_t seed, double noise_sd,
                        const BatchOptions& o) {
  JointSeries series;
  series.dt_s = kDt;
  series.s = excitation(seed);
  std::vector<double> rate, acceleration;
  differentiate(series.s, kDt, rate, acceleration);
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::normal_distribution<double> noise(0.0, noise_sd > 0.0 ? noise_sd : 1.0);
  series.torque_n_m.resize(series.s.size());
  for (std::size_t i = 0; i < series.s.size(); ++i) {
    const double s = series.s[i];
    double g = 0.0;
    if (gravity == Gravity::kPolynomial) {
      double power = 1.0;
      for (double c : truth.gravity) {
        g += c * power;
        power *= s;
      }
    } else {
      g = truth.p * std::cos(truth.rate * s) + truth.q * std::sin(truth.rate * s);
    }
    series.torque_n_m[i] = g + truth.inertia * acceleration[i] + truth.viscous * rate[i] +
                           truth.coulomb * std::tanh(rate[i] / o.coulomb_velocity_scale) +
                           (noise_sd > 0.0 ? noise(rng) : 0.0);
  }
  series.valid.assign(series.s.size(), 1);
  return series;
}

Truth random_truth(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  std::uniform_real_distribution<double> c(-0.2, 0.2);
  Truth t;
  t.inertia = 0.002 * u(rng);
  t.viscous = 0.01 * u(rng);
  t.coulomb = 0.02 * u(rng);
  for (double& g : t.gravity) g = c(rng);
  // |alpha| h of the shipped devices is about 1 rad per scaled unit (7.6 deg/V over 8 V); much
  // below, cos(k s) over s in [-0.8, 0.8] is nearly a parabola and the rate is not determined.
  t.rate = std::uniform_real_distribution<double>(0.8, 1.4)(rng);
  const double angle = 2.0 * std::numbers::pi * u(rng);
  t.p = 0.3 * std::cos(angle);
  t.q = 0.3 * std::sin(angle);
  return t;
}

double rms(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += v * v;
  return std::sqrt(sum / static_cast<double>(x.size()));
}

// The blocks of a series of kDuration with the default edge and block length.
int expected_blocks(const BatchOptions& o) {
  return static_cast<int>(std::ceil((kDuration - 2.0 * o.edge_s) / 2.0));
}

TEST(FrictionFit, RecoversExactParametersWithoutNoise) {
  const BatchOptions o = unsmoothed();
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Truth t = random_truth(seed);
    const JointSeries series = make_series(t, Gravity::kPolynomial, seed, 0.0, o);
    const FrictionFit fit = fit_friction(series, o);
    ASSERT_TRUE(fit.ok) << "seed " << seed;
    EXPECT_NEAR(fit.viscous_n_m_s, t.viscous, 1e-9 * t.viscous) << "seed " << seed;
    EXPECT_NEAR(fit.coulomb_n_m, t.coulomb, 1e-9 * t.coulomb) << "seed " << seed;
    // The residual comes from y'y - 2 b'X'y + b'X'X b: a cancellation with a floor of about
    // sqrt(machine epsilon) (1.5e-8) of the torque's RMS; a wrong column would leave 1e-3 or more.
    EXPECT_LT(fit.residual_rms_n_m, 1e-6 * rms(series.torque_n_m)) << "seed " << seed;
  }
}

TEST(FrictionFit, IntervalsCoverTheTruthAtTheNominalRate) {
  const BatchOptions o = unsmoothed();
  constexpr int kSeeds = 200;
  const double tq = student_t_975(expected_blocks(o) - 1);
  int viscous_covered = 0, coulomb_covered = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Truth t = random_truth(seed);
    const FrictionFit fit = fit_friction(make_series(t, Gravity::kPolynomial, seed, 0.01, o), o);
    ASSERT_TRUE(fit.ok) << "seed " << seed;
    ASSERT_GT(fit.viscous_sd_n_m_s, 0.0) << "seed " << seed;
    if (std::abs(fit.viscous_n_m_s - t.viscous) <= tq * fit.viscous_sd_n_m_s) ++viscous_covered;
    if (std::abs(fit.coulomb_n_m - t.coulomb) <= tq * fit.coulomb_sd_n_m) ++coulomb_covered;
  }
  // 200 seeds: the binomial standard deviation of a 95 % rate is 1.5 %; 88-99.5 % allows the
  // cluster-robust covariance's small-sample shortfall at 10 blocks and still catches a
  // covariance off by a factor of two (about 70 % or 100 %).
  std::printf("friction, %d seeds: viscous covered %d, Coulomb %d\n", kSeeds, viscous_covered,
              coulomb_covered);
  for (const int covered : {viscous_covered, coulomb_covered}) {
    EXPECT_GE(covered, 176) << covered << " of " << kSeeds;
    EXPECT_LE(covered, 199) << covered << " of " << kSeeds;
  }
}

TEST(CosineFit, RecoversExactParametersWithoutNoise) {
  const BatchOptions o = unsmoothed();
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Truth t = random_truth(seed);
    const JointSeries series = make_series(t, Gravity::kCosine, seed, 0.0, o);
    const CosineFit fit = fit_cosine(series, o, 1.1 * t.rate, 1.3);
    ASSERT_TRUE(fit.ok) << "seed " << seed;
    // The rate search minimises a residual formed by cancellation (torque'torque - b'A^-1 b,
    // floor about machine epsilon times torque'torque), quadratic in the rate error: the flat
    // minimum is found to about sqrt(epsilon) relative (measured up to 5e-7), not to Brent's
    // 2.5e-8 in log k. The linear parameters follow the rate.
    EXPECT_NEAR(fit.rate_rad_per_unit, t.rate, 2e-6 * t.rate) << "seed " << seed;
    EXPECT_NEAR(fit.amplitude_n_m, std::hypot(t.p, t.q), 1e-5 * std::hypot(t.p, t.q))
        << "seed " << seed;
    EXPECT_NEAR(std::remainder(fit.phase_rad - std::atan2(t.q, t.p), 2.0 * std::numbers::pi), 0.0,
                1e-5)
        << "seed " << seed;
    EXPECT_EQ(fit.sign_alpha, t.p >= 0.0 ? 1.0 : -1.0) << "seed " << seed;
    EXPECT_NEAR(fit.inertia_n_m_s2, t.inertia, 1e-5 * t.inertia) << "seed " << seed;
    EXPECT_NEAR(fit.viscous_n_m_s, t.viscous, 1e-5 * t.viscous) << "seed " << seed;
    EXPECT_NEAR(fit.coulomb_n_m, t.coulomb, 1e-5 * t.coulomb) << "seed " << seed;
  }
}

TEST(CosineFit, RateIntervalCoversTheTruthAtTheNominalRate) {
  const BatchOptions o = unsmoothed();
  constexpr int kSeeds = 200;
  int covered = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Truth t = random_truth(seed);
    const CosineFit fit =
        fit_cosine(make_series(t, Gravity::kCosine, seed, 0.01, o), o, 1.1 * t.rate, 1.3);
    ASSERT_TRUE(fit.ok) << "seed " << seed;
    ASSERT_GT(fit.rate_sd, 0.0) << "seed " << seed;
    const double tq = student_t_975(fit.blocks - 1);
    if (std::abs(fit.rate_rad_per_unit - t.rate) <= tq * fit.rate_sd) ++covered;
  }
  std::printf("cosine, %d seeds: rate covered %d\n", kSeeds, covered);
  EXPECT_GE(covered, 176) << covered << " of " << kSeeds;
  EXPECT_LE(covered, 199) << covered << " of " << kSeeds;
}

TEST(SingleJointFits, DegenerateSeriesAreRefused) {
  const BatchOptions o = unsmoothed();
  const Truth t = random_truth(1);
  const JointSeries good = make_series(t, Gravity::kCosine, 1, 0.0, o);
  // No usable rate guess.
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    EXPECT_FALSE(fit_cosine(good, o, bad, 1.3).ok) << bad;
  }
  // The truth outside the search interval: the optimum sits on its edge, no rate is claimed.
  EXPECT_FALSE(fit_cosine(good, o, 2.0 * t.rate, 1.3).ok);
  // Too short to fit (less than the edges).
  JointSeries shorter = good;
  shorter.s.resize(500);
  shorter.torque_n_m.resize(500);
  shorter.valid.resize(500);
  EXPECT_FALSE(fit_cosine(shorter, o, t.rate, 1.3).ok);
  EXPECT_FALSE(fit_friction(shorter, o).ok);
  // Every sample invalid: nothing is fitted.
  JointSeries invalid = good;
  invalid.valid.assign(invalid.s.size(), 0);
  EXPECT_FALSE(fit_cosine(invalid, o, t.rate, 1.3).ok);
  EXPECT_FALSE(fit_friction(invalid, o).ok);
  // No motion: the friction and inertia columns vanish; there is no answer to give.
  JointSeries still = good;
  still.s.assign(still.s.size(), 0.3);
  EXPECT_FALSE(fit_cosine(still, o, t.rate, 1.3).ok);
  EXPECT_FALSE(fit_friction(still, o).ok);
}

TEST(FastRows, KeepsRowsAtLeastTheFractionOfTheSweepSpeed) {
  // Speeds 0..99: the 90th percentile (index 89.1 of the sorted speeds, truncated) is 89.
  std::vector<std::size_t> rows(100);
  std::vector<double> rate(100);
  for (std::size_t i = 0; i < 100; ++i) {
    rows[i] = i;
    rate[i] = (i % 2 == 0 ? 1.0 : -1.0) * static_cast<double>(i);
  }
  EXPECT_EQ(fast_rows(rows, rate, 0.0), rows);
  const std::vector<std::size_t> kept = fast_rows(rows, rate, 0.5);
  ASSERT_EQ(kept.size(), 100u - 45u);  // |rate| >= 44.5
  EXPECT_EQ(kept.front(), 45u);
  EXPECT_EQ(kept.back(), 99u);
}

}  // namespace
}  // namespace gravitas::estimator
