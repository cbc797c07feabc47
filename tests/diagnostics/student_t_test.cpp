// Student's t as a normal deviate, against published quantiles and its own defining identities.
#include "diagnostics/student_t.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace gravitas::diagnostics {
namespace {

TEST(StudentT, NormalQuantileInvertsTheTail) {
  EXPECT_NEAR(normal_upper_quantile(0.025), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_upper_quantile(0.5), 0.0, 1e-14);
  EXPECT_NEAR(normal_upper_quantile(0.975), -1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_upper_quantile(9.8658765e-10), 6.0, 1e-6);
  for (const double z : {0.1, 1.0, 3.0, 4.5, 8.0, 20.0, 30.0}) {
    EXPECT_NEAR(normal_upper_quantile(normal_upper_tail(z)), z, 1e-9 * z) << z;
  }
}

TEST(StudentT, IncompleteBetaKnownValues) {
  // I_x(1, 1) = x; I_x(a, 1) = x^a; I_x(1, b) = 1 - (1 - x)^b; symmetry I_x(a, b) = 1 - I_{1-x}(b,
  // a).
  EXPECT_NEAR(regularized_incomplete_beta(0.3, 1.0, 1.0), 0.3, 1e-14);
  EXPECT_NEAR(regularized_incomplete_beta(0.7, 3.5, 1.0), std::pow(0.7, 3.5), 1e-13);
  EXPECT_NEAR(regularized_incomplete_beta(0.2, 1.0, 4.5), 1.0 - std::pow(0.8, 4.5), 1e-13);
  EXPECT_NEAR(regularized_incomplete_beta(0.35, 2.5, 7.0),
              1.0 - regularized_incomplete_beta(0.65, 7.0, 2.5), 1e-13);
}

// Published two-sided quantiles of Student's t map to the normal's.
TEST(StudentT, PublishedQuantilesMapToTheNormals) {
  struct Case {
    double dof, t, z;
  };
  const Case cases[] = {
      {1, 12.706204736, 1.959963985}, {5, 2.570581836, 1.959963985}, {10, 2.228138852, 1.959963985},
      {30, 2.042272456, 1.959963985}, {5, 4.032142984, 2.575829304}, {10, 3.169272673, 2.575829304},
      {20, 3.849516275, 3.290526731}, {120, 3.373454, 3.290526731},
  };
  for (const Case& c : cases) {
    EXPECT_NEAR(student_t_as_normal(c.t, c.dof), c.z, 2e-6) << "dof " << c.dof;
    EXPECT_NEAR(student_t_as_normal(-c.t, c.dof), -c.z, 2e-6) << "dof " << c.dof;
  }
}

TEST(StudentT, MonotoneAndTendsToTheNormal) {
  for (const double dof : {2.0, 7.5, 40.0, 1e3, 1e5}) {
    double previous = -1e9;
    for (double t = -60.0; t <= 60.0; t += 0.25) {
      const double z = student_t_as_normal(t, dof);
      ASSERT_TRUE(std::isfinite(z)) << "dof " << dof << " t " << t;
      ASSERT_GE(z, previous) << "dof " << dof << " t " << t;
      ASSERT_LE(std::abs(z), std::abs(t) + 1e-9) << "dof " << dof << " t " << t;
      previous = z;
    }
  }
  EXPECT_NEAR(student_t_as_normal(4.5, 1e5), 4.5, 2e-3);
  EXPECT_DOUBLE_EQ(student_t_as_normal(4.5, 1e7), 4.5);
  EXPECT_EQ(student_t_as_normal(1e300, 3.0), 37.0);
}

// The transform is a probability integral transform: t samples come out standard normal (tail
// frequencies at 2 and 3 sigma, over a seeded sample).
TEST(StudentT, TransformedSamplesAreStandardNormal) {
  std::mt19937_64 rng(20261220);
  const double dof = 6.0;
  std::student_t_distribution<double> t(dof);
  const int n = 200000;
  int beyond2 = 0, beyond3 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = std::abs(student_t_as_normal(t(rng), dof));
    beyond2 += z >= 2.0;
    beyond3 += z >= 3.0;
  }
  EXPECT_NEAR(beyond2 / static_cast<double>(n), 2 * normal_upper_tail(2.0), 0.0015)
      << "seed 20261220";
  EXPECT_NEAR(beyond3 / static_cast<double>(n), 2 * normal_upper_tail(3.0), 0.0004)
      << "seed 20261220";
}

}  // namespace
}  // namespace gravitas::diagnostics
