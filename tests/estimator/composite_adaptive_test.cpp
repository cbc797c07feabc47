#include "estimator/composite_adaptive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace gravitas::estimator {
namespace {

// Property: with a persistently exciting regressor and exact torques, the prediction-error part
// of the law converges to the true parameters from zero, and ||P|| stays below k0, for many seeds.
TEST(CompositeAdaptive, ConvergesToTruthAndBoundsGain) {
  CompositeAdaptiveModel m;
  m.tracking_weight = 0.0;
  m.forgetting_rate_per_s = 0.5;
  m.gain_bound = 1e3;
  m.initial_gain = 10.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    const int p = 5;
    ParameterVector truth(p);
    for (int i = 0; i < p; ++i) truth(i) = n(rng);
    CompositeAdaptiveData d;
    initialise(m, d, p);
    RegressorMatrix y = RegressorMatrix::Zero(1, p);
    RowVector sigma = RowVector::Zero(1);
    for (int k = 0; k < 20000; ++k) {
      RegressorMatrix w(1, p);
      for (int i = 0; i < p; ++i) w(0, i) = n(rng);
      RowVector tau = w * truth;
      ASSERT_TRUE(update(m, d, y, sigma, w, tau)) << "seed " << seed;
      ASSERT_LE(d.gain.norm(), m.gain_bound * (1.0 + 1e-9)) << "seed " << seed;
    }
    EXPECT_LT((d.estimate - truth).norm(), 1e-3 * truth.norm()) << "seed " << seed;
  }
}

// Without excitation the gain grows towards k0 but never past it (bounded-gain forgetting).
TEST(CompositeAdaptive, GainBoundedWithoutExcitation) {
  CompositeAdaptiveModel m;
  m.forgetting_rate_per_s = 2.0;
  m.gain_bound = 100.0;
  m.initial_gain = 1.0;
  CompositeAdaptiveData d;
  initialise(m, d, 3);
  RegressorMatrix w = RegressorMatrix::Zero(1, 3);
  RowVector z = RowVector::Zero(1);
  for (int k = 0; k < 100000; ++k) ASSERT_TRUE(update(m, d, w, z, w, z));
  EXPECT_LE(d.gain.norm(), m.gain_bound);
  EXPECT_GT(d.gain.norm(), 0.5 * m.gain_bound);
}

TEST(CompositeAdaptive, RejectsNonFiniteInputWithoutChange) {
  CompositeAdaptiveModel m;
  CompositeAdaptiveData d;
  initialise(m, d, 2);
  RegressorMatrix w = RegressorMatrix::Ones(1, 2);
  RowVector tau(1);
  tau << std::nan("");
  RowVector z = RowVector::Zero(1);
  EXPECT_FALSE(update(m, d, w, z, w, tau));
  EXPECT_TRUE(d.estimate.isZero());
}

TEST(CompositeAdaptive, RejectsBadConfiguration) {
  CompositeAdaptiveModel m;
  m.initial_gain = m.gain_bound;
  CompositeAdaptiveData d;
  EXPECT_THROW(initialise(m, d, 4), std::invalid_argument);
}

}  // namespace
}  // namespace gravitas::estimator
