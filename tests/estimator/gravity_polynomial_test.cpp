#include "estimator/gravity_polynomial.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <random>

namespace gravitas::estimator {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Least-squares polynomial of G(q) = sign(alpha) A cos(alpha q + beta_g) over s in [-1, 1].
Eigen::VectorXd fit_cosine(int degree, double alpha, double beta_g, double amplitude,
                           const SensorScaling& scaling) {
  const int n = 400;
  Eigen::MatrixXd a(n, degree + 1);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double s = -1.0 + 2.0 * i / (n - 1);
    Eigen::VectorXd row(degree + 1);
    polynomial_basis(degree, s, row);
    a.row(i) = row.transpose();
    const double q = scaling.to_volts(s);
    b(i) = (alpha > 0 ? 1.0 : -1.0) * amplitude * std::cos((alpha * q + beta_g) * kDeg);
  }
  return a.colPivHouseholderQr().solve(b);
}

TEST(GravityPolynomial, EvaluationMatchesHorner) {
  Eigen::VectorXd c(4);
  c << 1.0, -2.0, 0.5, 3.0;
  const double s = 0.37;
  EXPECT_NEAR(evaluate_polynomial(c, s), 1.0 - 2.0 * s + 0.5 * s * s + 3.0 * s * s * s, 1e-14);
  EXPECT_NEAR(evaluate_polynomial_derivative(c, s), -2.0 + s + 9.0 * s * s, 1e-14);
}

// Property: over many random gains (both signs) and offsets, degree 4 recovers the gain within
// 0.3 % and the gravity-referenced offset within 0.1 deg; degree 2 within the paper's envelope.
TEST(GravityPolynomial, RecoversGainAndOffsetOverRandomCases) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> gain(5.0, 10.0);
  std::uniform_real_distribution<double> center(-25.0, 25.0);
  std::bernoulli_distribution negative(0.5);
  const SensorScaling scaling{0.0, 8.0};
  for (int trial = 0; trial < 200; ++trial) {
    const double alpha = (negative(rng) ? -1.0 : 1.0) * gain(rng);
    const double beta_g = center(rng);
    for (int degree : {2, 4}) {
      const Eigen::VectorXd c = fit_cosine(degree, alpha, beta_g, 0.4, scaling);
      const PolynomialRecovery r = recover_gain_offset(c, scaling, -1.0, 1.0);
      ASSERT_TRUE(r.ok) << "trial " << trial << " degree " << degree << ": " << r.reason;
      const double gain_tol = degree == 2 ? 0.05 : 0.003;
      const double offset_tol = degree == 2 ? 1.0 : 0.1;
      EXPECT_NEAR(r.gain_deg_per_v / alpha, 1.0, gain_tol)
          << "trial " << trial << " degree " << degree << " alpha " << alpha;
      EXPECT_NEAR(r.gravity_offset_deg, beta_g, offset_tol)
          << "trial " << trial << " degree " << degree;
      EXPECT_NEAR(r.amplitude_n_m, 0.4, degree == 2 ? 0.02 : 0.002);
    }
  }
}

TEST(GravityPolynomial, NegativeGainGivesMinimum) {
  const SensorScaling scaling{0.0, 8.0};
  const Eigen::VectorXd c = fit_cosine(4, -7.638, -10.0, 0.3, scaling);
  const PolynomialRecovery r = recover_gain_offset(c, scaling, -1.0, 1.0);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_LT(r.gain_deg_per_v, 0.0);
  EXPECT_LT(evaluate_polynomial(c, r.extremum_s), 0.0);
}

TEST(GravityPolynomial, ExtremumOutsideVisitedRangeIsRejected) {
  const SensorScaling scaling{0.0, 8.0};
  // Horizontal pose at q = -80 deg / 7.6 deg/V, far outside the visited range.
  const Eigen::VectorXd c = fit_cosine(2, 7.6, 80.0, 0.3, scaling);
  const PolynomialRecovery r = recover_gain_offset(c, scaling, -0.5, 0.5);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.reason.empty());
}

TEST(GravityPolynomial, NonFiniteCoefficientsAreRejected) {
  Eigen::VectorXd c(3);
  c << 0.1, std::nan(""), -0.2;
  const PolynomialRecovery r = recover_gain_offset(c, SensorScaling{0.0, 8.0}, -1.0, 1.0);
  EXPECT_FALSE(r.ok);
}

}  // namespace
}  // namespace gravitas::estimator
