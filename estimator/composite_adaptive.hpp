#pragma once
// Slotine-Li composite adaptive law (paper eqs 3-6) with bounded-gain-forgetting:
//   a_dot = -P (c1 Y^T s + c2 W^T e),   e = W a - tau_f   (filtered-torque prediction error)
//   d/dt P^-1 = -lambda(t) P^-1 + W^T W,   lambda(t) = lambda0 (1 - ||P|| / k0).
// Y is the control regressor (evaluated on the reference velocity and acceleration), s the
// sliding variable, W the filtered regressor and tau_f the equally filtered applied torque.
//
// Discretisation: the information update over one period is applied exactly through the matrix
// inversion lemma (P stays symmetric positive definite, no Riccati drift), and the parameter step
// uses the updated P, which keeps the prediction term stable for any excitation strength.

#include "estimator/fixed_types.hpp"

namespace gravitas::estimator {

struct CompositeAdaptiveModel {
  double tracking_weight = 0.01;       ///< c1; must stay well below c2 (0.05 saturated two joints)
  double prediction_weight = 1.0;      ///< c2
  double forgetting_rate_per_s = 0.2;  ///< lambda0
  double gain_bound = 1e4;             ///< k0: upper bound of ||P|| (Frobenius norm)
  double initial_gain = 1e3;           ///< P(0) = initial_gain * I; its norm must be below k0
  double dt_s = 1e-3;

  /// Throws std::invalid_argument on non-positive values or ||P(0)|| >= k0 for `parameters`.
  void validate(int parameters) const;
};

struct CompositeAdaptiveData {
  ParameterVector estimate;          ///< a_hat
  ParameterMatrix gain;              ///< P
  double forgetting_per_s = 0.0;     ///< lambda at the last update
  double prediction_error_sq = 0.0;  ///< ||e||^2 at the last update
  long updates = 0;
};

/// Zero initial estimates and P = initial_gain * I for `parameters` unknowns.
void initialise(const CompositeAdaptiveModel& model, CompositeAdaptiveData& data, int parameters);

/// One period of the law. Shapes: y and w are rows x parameters, sliding and filtered_torque have
/// `rows` entries. Returns false (and changes nothing) if any input is not finite.
bool update(const CompositeAdaptiveModel& model, CompositeAdaptiveData& data,
            const RegressorMatrix& y, const RowVector& sliding, const RegressorMatrix& w,
            const RowVector& filtered_torque);

}  // namespace gravitas::estimator
