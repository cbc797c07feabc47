#include "diagnostics/student_t.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gravitas::diagnostics {
namespace {

constexpr double kMaxZ = 37.0;

/// Continued fraction of I_x(a, b) (modified Lentz), converging for x < (a + 1) / (a + b + 2).
double beta_fraction(double x, double a, double b) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-15;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 400; ++m) {
    const double m2 = 2.0 * m;
    double num = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + num * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + num / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + num * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + num / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1.0) < kEps) break;
  }
  return h;
}

/// log of x^a (1 - x)^b / (a B(a, b)), the prefactor of the continued fraction.
double log_prefactor(double x, double a, double b) {
  return std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) +
         b * std::log1p(-x) - std::log(a);
}

}  // namespace

double regularized_incomplete_beta(double x, double a, double b) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  if (x < (a + 1.0) / (a + b + 2.0)) {
    return std::exp(log_prefactor(x, a, b)) * beta_fraction(x, a, b);
  }
  return 1.0 - std::exp(log_prefactor(1.0 - x, b, a)) * beta_fraction(1.0 - x, b, a);
}

double normal_upper_tail(double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); }

double normal_upper_quantile(double p) {
  if (!(p > 0.0)) return std::numeric_limits<double>::infinity();
  if (!(p < 1.0)) return -std::numeric_limits<double>::infinity();
  if (p > 0.5) return -normal_upper_quantile(1.0 - p);
  // Start from the tail's asymptote, then Newton on log Q(z) = log p (well conditioned far out).
  const double l = -2.0 * std::log(p);
  double z = std::sqrt(std::max(0.0, l - std::log(l * 2.0 * M_PI)));
  if (p > 0.3) z = 0.0;
  for (int i = 0; i < 60; ++i) {
    const double q = normal_upper_tail(z);
    if (!(q > 0.0)) break;
    const double density = std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI);
    const double step = (std::log(q) - std::log(p)) * q / density;
    z += step;
    if (std::abs(step) < 1e-13 * std::max(1.0, std::abs(z))) break;
  }
  return z;
}

double student_t_as_normal(double t, double dof) {
  if (!std::isfinite(t)) return std::isnan(t) ? t : std::copysign(kMaxZ, t);
  if (dof >= 1e6) return std::clamp(t, -kMaxZ, kMaxZ);
  // Two-sided tail: P(|T| >= |t|) = I_{dof / (dof + t^2)}(dof / 2, 1 / 2).
  const double x = dof / (dof + t * t);
  const double two_sided = regularized_incomplete_beta(x, 0.5 * dof, 0.5);
  if (!(two_sided > 1e-300)) return std::copysign(kMaxZ, t);
  const double z = std::min(kMaxZ, std::max(0.0, normal_upper_quantile(0.5 * two_sided)));
  return std::copysign(z, t);
}

}  // namespace gravitas::diagnostics
