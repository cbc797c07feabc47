#include "estimator/triangle_excitation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace gravitas::estimator {
namespace {

TEST(TriangleExcitation, StaysWithinLimitsAndIsContinuous) {
  TriangleExcitation e;
  e.low = -0.7;
  e.high = 0.9;
  e.period_s = 3.0;
  e.corner_blend_s = 0.04;
  e.soft_start_s = 2.0;
  e.start = 0.5;
  validate(e);
  const double dt = 1e-4;
  ReferenceSample prev = evaluate(e, 0.0);
  EXPECT_NEAR(prev.position, 0.5, 1e-12);
  EXPECT_NEAR(prev.velocity, 0.0, 1e-12);
  for (double t = dt; t < 20.0; t += dt) {
    const ReferenceSample r = evaluate(e, t);
    ASSERT_LE(r.position, e.high + 1e-9) << "t " << t;
    ASSERT_GE(r.position, std::min(e.low, e.start) - 1e-9) << "t " << t;
    // Derivatives integrate to the next sample (finite differences).
    ASSERT_NEAR((r.position - prev.position) / dt, 0.5 * (r.velocity + prev.velocity), 1e-3)
        << "t " << t;
    if (std::abs(r.acceleration - prev.acceleration) < 1.0) {
      ASSERT_NEAR((r.velocity - prev.velocity) / dt, 0.5 * (r.acceleration + prev.acceleration),
                  1e-2)
          << "t " << t;
    }
    prev = r;
  }
}

TEST(TriangleExcitation, FullAmplitudeAfterSoftStart) {
  TriangleExcitation e;
  e.low = -0.8;
  e.high = 0.8;
  e.period_s = 4.0;
  e.corner_blend_s = 0.0;
  e.soft_start_s = 3.0;
  const double peak = evaluate(e, 5.0).position;  // corner at T/4 + 4 s = 5 s
  EXPECT_NEAR(peak, 0.8, 1e-9);
  EXPECT_NEAR(evaluate(e, 7.0).position, -0.8, 1e-9);
  EXPECT_NEAR(evaluate(e, 6.0).velocity, -0.8, 1e-9);  // slope 4 A / T = 0.8
}

TEST(TriangleExcitation, RejectsBadConfiguration) {
  TriangleExcitation e;
  e.high = e.low;
  EXPECT_THROW(validate(e), std::invalid_argument);
  e = TriangleExcitation{};
  e.corner_blend_s = e.period_s;
  EXPECT_THROW(validate(e), std::invalid_argument);
}

TEST(QuinticMove, RestToRest) {
  const ReferenceSample a = quintic_move(0.2, -0.4, 1.5, 0.0);
  const ReferenceSample b = quintic_move(0.2, -0.4, 1.5, 1.5);
  EXPECT_NEAR(a.position, 0.2, 1e-12);
  EXPECT_NEAR(b.position, -0.4, 1e-12);
  EXPECT_NEAR(b.velocity, 0.0, 1e-12);
  EXPECT_NEAR(quintic_move(0.2, -0.4, 1.5, 0.75).position, -0.1, 1e-12);
}

}  // namespace
}  // namespace gravitas::estimator
