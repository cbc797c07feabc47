#pragma once
// Gravity in sensor space (paper eqs 12-13) and the post-processing that turns the fitted
// polynomial into the sensor gain and a gravity-referenced offset (eqs 14-20).
//
// For one joint with the others locked, the holding torque towards +q is
//   G(q) = sign(alpha) * A * cos(theta + phi),  theta = alpha * q + beta,
// with A = m l_c g > 0. The adaptive law fits G as a polynomial in the scaled sensor value s.

#include <string>

#include "estimator/fixed_types.hpp"
#include "estimator/sensor_scaling.hpp"

namespace gravitas::estimator {

inline constexpr int kMaxPolynomialDegree = 8;

/// Writes [1, s, s^2, ..., s^degree] into `basis` (size degree + 1).
void polynomial_basis(int degree, double s, Eigen::Ref<Eigen::VectorXd> basis);
[[nodiscard]] double evaluate_polynomial(const Eigen::Ref<const Eigen::VectorXd>& coefficients,
                                         double s);
[[nodiscard]] double evaluate_polynomial_derivative(
    const Eigen::Ref<const Eigen::VectorXd>& coefficients, double s);

struct PolynomialRecoveryOptions {
  int grid_points = 401;  ///< samples of the visited range used to locate and fit
};

/// What the arccos post-processing recovered. offset is gravity-referenced: theta + phi at q = 0.
struct PolynomialRecovery {
  bool ok = false;
  std::string reason;               ///< why it failed (empty when ok)
  double gain_deg_per_v = 0.0;      ///< alpha, sign from the extremum (paper's rule)
  double gravity_offset_deg = 0.0;  ///< beta + phi
  double amplitude_n_m = 0.0;       ///< |G| at the extremum: m l_c g
  double extremum_s = 0.0;          ///< scaled sensor value of the extremum
};

/// Post-processing of eqs 17-20. The extremum must lie inside [s_min, s_max] (the visited range):
/// its sign gives sign(alpha) (a minimum means alpha < 0), its magnitude normalises the cosine.
/// The arccos branch is resolved by the side of the extremum; the straight-line fit of the angle
/// over q is weighted by (1 - c^2), the inverse error gain of arccos near the extremum.
[[nodiscard]] PolynomialRecovery recover_gain_offset(
    const Eigen::Ref<const Eigen::VectorXd>& coefficients, const SensorScaling& scaling,
    double s_min, double s_max, const PolynomialRecoveryOptions& options = {});

}  // namespace gravitas::estimator
