// The batch fits' signal preparation against its definition: zero-phase smoothing is `stages`
// first-order lags forward, one after the other, then the same backward; the fused sweep must
// give every bit of that, for stage counts inside and beyond one fused sweep (8).
#include "estimator/batch_signals.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace gravitas::estimator {
namespace {

std::vector<double> stage_by_stage(std::vector<double> x, double omega, int stages, double dt) {
  const double g = 1.0 - std::exp(-omega * dt);
  for (int k = 0; k < stages; ++k) {
    double y = x.front();
    for (double& v : x) {
      y += g * (v - y);
      v = y;
    }
  }
  for (int k = 0; k < stages; ++k) {
    double y = x.back();
    for (auto it = x.rbegin(); it != x.rend(); ++it) {
      y += g * (*it - y);
      *it = y;
    }
  }
  return x;
}

TEST(BatchSignals, FusedSmoothingIsBitIdenticalToStageByStage) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    std::vector<double> x(1 + seed * 97);
    for (double& v : x) v = noise(rng);
    for (int stages = 1; stages <= 19; ++stages) {
      std::vector<double> fused;
      smooth_zero_phase(x, 60.0, stages, 1e-3, fused);
      EXPECT_EQ(fused, stage_by_stage(x, 60.0, stages, 1e-3))
          << "seed " << seed << ", " << stages << " stages";
    }
  }
}

TEST(BatchSignals, DifferentiateIsDerivativesAtEverySample) {
  std::vector<double> x(50);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.3 * static_cast<double>(i * i);
  std::vector<double> rate, acceleration;
  differentiate(x, 0.01, rate, acceleration);
  ASSERT_EQ(rate.size(), x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Derivatives d = derivatives_at(x, i, 0.01);
    EXPECT_EQ(rate[i], d.rate) << i;
    EXPECT_EQ(acceleration[i], d.acceleration) << i;
  }
  // A parabola 0.3 i^2 at dt 0.01: x'' = 0.6 / dt^2 everywhere, ends included.
  EXPECT_NEAR(acceleration.front(), 6000.0, 1e-6);
  EXPECT_NEAR(acceleration.back(), 6000.0, 1e-6);
  EXPECT_NEAR(rate[10], 2 * 0.3 * 10 / 0.01, 1e-9);
  EXPECT_EQ(rate.front(), rate[1]);
  const std::vector<double> short_signal{1.0, 2.0};
  EXPECT_EQ(derivatives_at(short_signal, 0, 0.01).rate, 0.0);
}

TEST(BatchSignals, SmoothingPassesStraightStretchesAndConstants) {
  // The zero-phase cascade has unit DC gain and, being symmetric, no lag: a line is unchanged
  // away from the edges (each edge starts the lags at rest, a transient of a few time constants),
  // a constant everywhere; no stages pass the samples through bit for bit.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    const double a = u(rng), b = u(rng);
    std::vector<double> line(3000), constant(3000, a);
    for (std::size_t i = 0; i < line.size(); ++i) line[i] = a + b * 1e-3 * static_cast<double>(i);
    std::vector<double> smoothed;
    smooth_zero_phase(line, 60.0, 2, 1e-3, smoothed);
    // 60 rad/s, 2 stages: e^-(60 * 0.5) of the edge transient is left 0.5 s in.
    for (std::size_t i = 500; i + 500 < line.size(); ++i) {
      ASSERT_NEAR(smoothed[i], line[i], 1e-9) << "seed " << seed << " sample " << i;
    }
    smooth_zero_phase(constant, 60.0, 3, 1e-3, smoothed);
    for (std::size_t i = 0; i < constant.size(); ++i) {
      ASSERT_NEAR(smoothed[i], a, 1e-15) << "seed " << seed << " sample " << i;
    }
    smooth_zero_phase(line, 60.0, 0, 1e-3, smoothed);
    EXPECT_EQ(smoothed, line) << "seed " << seed;
  }
}

}  // namespace
}  // namespace gravitas::estimator
