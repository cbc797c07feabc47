// The sensor scaling against its definition: the joint limits map to -1 and +1, volts and scaled
// values round-trip, and limits that are not finite and increasing are refused with the joint's
// name.
#include "estimator/sensor_scaling.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace gravitas::estimator {
namespace {

plant::JointDescription joint_with_limits(double min_v, double max_v) {
  plant::JointDescription j;
  j.name = "wrist";
  j.limit_min_v = min_v;
  j.limit_max_v = max_v;
  return j;
}

TEST(SensorScaling, LimitsMapToPlusMinusOneAndRoundTrip) {
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-9.0, 9.0);
    double lo = u(rng), hi = u(rng);
    if (lo > hi) std::swap(lo, hi);
    if (hi - lo < 0.1) hi = lo + 0.1;
    const SensorScaling s = scaling_for_joint(joint_with_limits(lo, hi));
    EXPECT_NEAR(s.to_scaled(lo), -1.0, 1e-14) << "seed " << seed;
    EXPECT_NEAR(s.to_scaled(hi), 1.0, 1e-14) << "seed " << seed;
    EXPECT_NEAR(s.to_volts(0.0), 0.5 * (lo + hi), 1e-14) << "seed " << seed;
    for (int k = 0; k < 20; ++k) {
      const double q = u(rng);
      EXPECT_NEAR(s.to_volts(s.to_scaled(q)), q, 1e-13) << "seed " << seed;
    }
  }
}

TEST(SensorScaling, RefusesLimitsThatAreNotFiniteAndIncreasing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [lo, hi] : {std::pair{1.0, 1.0}, std::pair{2.0, -2.0}, std::pair{nan, 1.0},
                               std::pair{-1.0, nan}, std::pair{-inf, 1.0}, std::pair{-1.0, inf}}) {
    try {
      (void)scaling_for_joint(joint_with_limits(lo, hi));
      ADD_FAILURE() << "limits " << lo << ", " << hi << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("wrist"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace gravitas::estimator
