// The integrators' Butcher tableaus: the order conditions of order 4, the low-dissipation
// method's stability polynomial and its consequences (no energy gain on an oscillator, loss of
// order y^10), and the observed order on a nonlinear problem.
#include "plant/integrator_tableau.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

namespace gravitas::plant {
namespace {

template <std::size_t S>
using Vector = std::array<double, S>;

template <std::size_t S>
Vector<S> times(const ButcherTableau<S>& t, const Vector<S>& v) {
  Vector<S> out{};
  for (std::size_t i = 0; i < S; ++i) {
    for (std::size_t j = 0; j < i; ++j) out[i] += t.a[i][j] * v[j];
  }
  return out;
}

template <std::size_t S>
double weigh(const ButcherTableau<S>& t, const Vector<S>& v) {
  double sum = 0.0;
  for (std::size_t i = 0; i < S; ++i) sum += t.b[i] * v[i];
  return sum;
}

template <std::size_t S>
Vector<S> hadamard(const Vector<S>& u, const Vector<S>& v) {
  Vector<S> out{};
  for (std::size_t i = 0; i < S; ++i) out[i] = u[i] * v[i];
  return out;
}

/// The eight order conditions of order 4 (rooted trees up to four nodes).
template <std::size_t S>
void expect_order_four(const ButcherTableau<S>& t) {
  Vector<S> e{};
  e.fill(1.0);
  const Vector<S> c = times(t, e);
  const Vector<S> c2 = hadamard(c, c);
  const Vector<S> ac = times(t, c);
  constexpr double kTol = 1e-15;
  EXPECT_NEAR(weigh(t, e), 1.0, kTol);
  EXPECT_NEAR(weigh(t, c), 1.0 / 2.0, kTol);
  EXPECT_NEAR(weigh(t, c2), 1.0 / 3.0, kTol);
  EXPECT_NEAR(weigh(t, ac), 1.0 / 6.0, kTol);
  EXPECT_NEAR(weigh(t, hadamard(c2, c)), 1.0 / 4.0, kTol);
  EXPECT_NEAR(weigh(t, hadamard(c, ac)), 1.0 / 8.0, kTol);
  EXPECT_NEAR(weigh(t, times(t, c2)), 1.0 / 12.0, kTol);
  EXPECT_NEAR(weigh(t, times(t, ac)), 1.0 / 24.0, kTol);
}

/// R(z) = 1 + sum_k b^T A^(k-1) e z^k.
template <std::size_t S>
std::complex<double> stability(const ButcherTableau<S>& t, std::complex<double> z) {
  Vector<S> v{};
  v.fill(1.0);
  std::complex<double> r = 1.0;
  std::complex<double> power = 1.0;
  for (std::size_t k = 1; k <= S; ++k) {
    power *= z;
    r += weigh(t, v) * power;
    v = times(t, v);
  }
  return r;
}

TEST(IntegratorTableau, BothMethodsHaveOrderFour) {
  expect_order_four(kClassicRk4);
  expect_order_four(kLowDissipationRk4);
}

TEST(IntegratorTableau, LowDissipationPolynomialCancelsTheY6AndY8Terms) {
  const auto& t = kLowDissipationRk4;
  Vector<6> v{};
  v.fill(1.0);
  for (int k = 0; k < 4; ++k) v = times(t, v);
  EXPECT_NEAR(weigh(t, v), 1.0 / 128.0, 1e-16);             // z^5
  EXPECT_NEAR(weigh(t, times(t, v)), 1.0 / 1152.0, 1e-16);  // z^6
  // On z = i y: |R|^2 - 1 = -(1/13824 - 1/16384) y^10 + y^12 / 1152^2, so never above 1 for
  // y <= 3 (where classical RK4 loses y^6 / 72 per step).
  for (double y = 0.05; y <= 3.0; y += 0.05) {
    const double gain = std::norm(stability(t, {0.0, y}));
    EXPECT_LE(gain, 1.0 + 1e-15) << "y " << y;
    const double predicted = 1.0 - (1.0 / 13824.0 - 1.0 / 16384.0) * std::pow(y, 10) +
                             std::pow(y, 12) / (1152.0 * 1152.0);
    EXPECT_NEAR(gain, predicted, 1e-13) << "y " << y;
  }
  const double rk4_loss = 1.0 - std::norm(stability(kClassicRk4, {0.0, 0.49}));
  const double low_loss = 1.0 - std::norm(stability(t, {0.0, 0.49}));
  EXPECT_GT(rk4_loss, 100.0 * low_loss);
  // Stable on the negative real axis (friction, damping) to z = -4.3.
  for (double x = 0.0; x <= 4.3; x += 0.01) EXPECT_LE(std::abs(stability(t, {-x, 0.0})), 1.0);
}

/// Error at t = 2 of a pendulum theta'' = -sin(theta) from (1, 0) in `steps` steps.
template <std::size_t S>
double pendulum_error(const ButcherTableau<S>& t, int steps) {
  using State = std::array<double, 2>;
  const auto f = [](const State& x) { return State{x[1], -std::sin(x[0])}; };
  const auto solve = [&](int n) {
    const double h = 2.0 / n;
    State x{1.0, 0.0};
    for (int step = 0; step < n; ++step) {
      std::array<State, S> k{};
      for (std::size_t i = 0; i < S; ++i) {
        State y = x;
        for (std::size_t j = 0; j < i; ++j) {
          for (std::size_t d = 0; d < 2; ++d) y[d] += h * t.a[i][j] * k[j][d];
        }
        k[i] = f(y);
      }
      for (std::size_t i = 0; i < S; ++i) {
        for (std::size_t d = 0; d < 2; ++d) x[d] += h * t.b[i] * k[i][d];
      }
    }
    return x[0];
  };
  return std::abs(solve(steps) - solve(4096));
}

TEST(IntegratorTableau, ObservedOrderIsFourOnAPendulum) {
  for (const double ratio :
       {pendulum_error(kClassicRk4, 20) / pendulum_error(kClassicRk4, 40),
        pendulum_error(kLowDissipationRk4, 20) / pendulum_error(kLowDissipationRk4, 40)}) {
    EXPECT_GT(ratio, 14.0);  // 2^4 = 16 for order 4
    EXPECT_LT(ratio, 40.0);
  }
}

}  // namespace
}  // namespace gravitas::plant
