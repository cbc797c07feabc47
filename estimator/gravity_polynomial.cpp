#include "estimator/gravity_polynomial.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gravitas::estimator {

namespace {
// Bisection halvings of a grid interval: 2^-60 of it is below double rounding.
constexpr int kBisectionSteps = 60;
// The weighted line fit is singular when its determinant is this small relative to its terms.
constexpr double kSingularLineFit = 1e-12;
}  // namespace

void polynomial_basis(int degree, double s, Eigen::Ref<Eigen::VectorXd> basis) {
  double power = 1.0;
  for (int i = 0; i <= degree; ++i) {
    basis(i) = power;
    power *= s;
  }
}

double evaluate_polynomial(const Eigen::Ref<const Eigen::VectorXd>& coefficients, double s) {
  double value = 0.0;
  for (Eigen::Index i = coefficients.size() - 1; i >= 0; --i) {
    value = value * s + coefficients(i);
  }
  return value;
}

double evaluate_polynomial_derivative(const Eigen::Ref<const Eigen::VectorXd>& coefficients,
                                      double s) {
  double value = 0.0;
  for (Eigen::Index i = coefficients.size() - 1; i >= 1; --i) {
    value = value * s + static_cast<double>(i) * coefficients(i);
  }
  return value;
}

PolynomialRecovery recover_gain_offset(const Eigen::Ref<const Eigen::VectorXd>& coefficients,
                                       const SensorScaling& scaling, double s_min, double s_max,
                                       const PolynomialRecoveryOptions& options) {
  PolynomialRecovery out;
  if (!coefficients.allFinite() || coefficients.size() < 3) {
    out.reason = "polynomial coefficients are not finite or the degree is below 2";
    return out;
  }
  if (!(s_max > s_min) || options.grid_points < 10) {
    out.reason = "visited range is empty";
    return out;
  }
  const int n = options.grid_points;
  const double step = (s_max - s_min) / (n - 1);

  // Stationary points: sign changes of G' on the grid, refined by bisection. The extremum of the
  // cosine is the one with the largest |G| whose curvature matches its sign (max if G > 0).
  bool found = false;
  double best_s = 0.0;
  double best_value = 0.0;
  double previous = evaluate_polynomial_derivative(coefficients, s_min);
  for (int i = 1; i < n; ++i) {
    const double s = s_min + step * i;
    const double current = evaluate_polynomial_derivative(coefficients, s);
    if ((previous <= 0.0) != (current <= 0.0)) {
      double lo = s - step;
      double hi = s;
      double f_lo = previous;
      for (int it = 0; it < kBisectionSteps; ++it) {
        const double mid = 0.5 * (lo + hi);
        const double f_mid = evaluate_polynomial_derivative(coefficients, mid);
        if ((f_mid <= 0.0) == (f_lo <= 0.0)) {
          lo = mid;
          f_lo = f_mid;
        } else {
          hi = mid;
        }
      }
      const double root = 0.5 * (lo + hi);
      const double value = evaluate_polynomial(coefficients, root);
      // A maximum has G' going from + to -; it must carry a positive value, a minimum negative.
      const bool is_maximum = previous > 0.0;
      if ((is_maximum && value > 0.0) || (!is_maximum && value < 0.0)) {
        if (!found || std::abs(value) > std::abs(best_value)) {
          found = true;
          best_s = root;
          best_value = value;
        }
      }
    }
    previous = current;
  }
  if (!found) {
    out.reason =
        "the fitted gravity polynomial has no cosine-like extremum inside the visited range "
        "(the excitation must cross the horizontal pose)";
    return out;
  }

  // Weighted straight-line fit of psi(q) = sign(s - s*) * arccos(G / G*) over q.
  double sw = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (int i = 0; i < n; ++i) {
    const double s = s_min + step * i;
    const double c = std::clamp(evaluate_polynomial(coefficients, s) / best_value, -1.0, 1.0);
    const double w = 1.0 - c * c;
    const double psi_deg = (s >= best_s ? 1.0 : -1.0) * std::acos(c) * 180.0 / std::numbers::pi;
    const double q = scaling.to_volts(s);
    sw += w;
    sx += w * q;
    sy += w * psi_deg;
    sxx += w * q * q;
    sxy += w * q * psi_deg;
  }
  const double det = sw * sxx - sx * sx;
  if (!(sw > 0.0) || !(std::abs(det) > kSingularLineFit * sw * sxx)) {
    out.reason = "the visited range is too narrow to fit the gain";
    return out;
  }
  const double slope = (sw * sxy - sx * sy) / det;
  const double intercept = (sy - slope * sx) / sw;
  const double sign_alpha = best_value > 0.0 ? 1.0 : -1.0;
  out.ok = true;
  out.gain_deg_per_v = sign_alpha * slope;
  out.gravity_offset_deg = sign_alpha * intercept;
  out.amplitude_n_m = std::abs(best_value);
  out.extremum_s = best_s;
  return out;
}

}  // namespace gravitas::estimator
