#include "estimator/lag_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gravitas::estimator {
namespace {

// The cascade's derivative outputs equal the filtered derivative of a smooth input: filter
// sin(w t), its derivative and second derivative as separate channels and compare.
TEST(LagFilter, DerivativeOutputsMatchFilteredDerivatives) {
  for (int stages : {2, 3, 4}) {
    const LagFilterModel m = LagFilterModel::make(30.0, stages, 1e-3);
    LagFilterData d;
    const double w = 2.0 * std::numbers::pi * 0.7;
    Eigen::VectorXd in(3);
    in << 0.0, w, 0.0;
    reset(m, d, in);
    double max_rate_err = 0.0, max_acc_err = 0.0;
    for (int k = 1; k < 20000; ++k) {
      const double t = k * 1e-3;
      in << std::sin(w * t), w * std::cos(w * t), -w * w * std::sin(w * t);
      step(m, d, in);
      if (t > 2.0) {
        max_rate_err =
            std::max(max_rate_err, std::abs(output_rate(m, d, 0, in(0)) - output(m, d, 1)));
        max_acc_err =
            std::max(max_acc_err, std::abs(output_acceleration(m, d, 0, in(0)) - output(m, d, 2)));
      }
    }
    EXPECT_LT(max_rate_err, 0.02 * w) << "stages " << stages;
    EXPECT_LT(max_acc_err, 0.03 * w * w) << "stages " << stages;
  }
}

TEST(LagFilter, UnitDcGain) {
  const LagFilterModel m = LagFilterModel::make(10.0, 3, 1e-3);
  LagFilterData d;
  Eigen::VectorXd in(1);
  in << 0.0;
  reset(m, d, in);
  in << 2.5;
  for (int k = 0; k < 5000; ++k) step(m, d, in);
  EXPECT_NEAR(output(m, d, 0), 2.5, 1e-9);
}

TEST(LagFilter, RejectsBadConfiguration) {
  EXPECT_THROW((void)LagFilterModel::make(0.0, 2, 1e-3), std::invalid_argument);
  EXPECT_THROW((void)LagFilterModel::make(10.0, 1, 1e-3), std::invalid_argument);
  EXPECT_THROW((void)LagFilterModel::make(10.0, 5, 1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace gravitas::estimator
