#include "estimator/composite_adaptive.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gravitas::estimator {

void CompositeAdaptiveModel::validate(int parameters) const {
  if (parameters < 1 || parameters > kMaxParameters) {
    throw std::invalid_argument("composite adaptive law: parameter count out of range");
  }
  if (!(tracking_weight >= 0.0) || !(prediction_weight > 0.0) || !(forgetting_rate_per_s >= 0.0) ||
      !(gain_bound > 0.0) || !(initial_gain > 0.0) || !(dt_s > 0.0)) {
    throw std::invalid_argument(
        "composite adaptive law: c1 >= 0, c2 > 0, lambda0 >= 0, k0 > 0, P0 > 0 and dt > 0 "
        "are required");
  }
  if (initial_gain * std::sqrt(static_cast<double>(parameters)) >= gain_bound) {
    throw std::invalid_argument("composite adaptive law: ||P(0)|| must be below the gain bound k0");
  }
}

void initialise(const CompositeAdaptiveModel& model, CompositeAdaptiveData& data, int parameters) {
  model.validate(parameters);
  data.estimate = ParameterVector::Zero(parameters);
  data.gain = ParameterMatrix::Identity(parameters, parameters) * model.initial_gain;
  data.forgetting_per_s = 0.0;
  data.prediction_error_sq = 0.0;
  data.updates = 0;
}

bool update(const CompositeAdaptiveModel& model, CompositeAdaptiveData& data,
            const RegressorMatrix& y, const RowVector& sliding, const RegressorMatrix& w,
            const RowVector& filtered_torque) {
  if (!y.allFinite() || !sliding.allFinite() || !w.allFinite() || !filtered_torque.allFinite()) {
    return false;
  }
  const double dt = model.dt_s;
  const double norm = data.gain.norm();
  const double lambda =
      std::max(0.0, model.forgetting_rate_per_s * (1.0 - norm / model.gain_bound));
  data.forgetting_per_s = lambda;

  // P^-1 <- (1 - lambda dt) P^-1 + dt W^T W, through the inversion lemma.
  ParameterMatrix& p = data.gain;
  p /= 1.0 - lambda * dt;
  if (w.rows() == 1) {
    // One moving joint (every gain phase): the lemma's solve is a division and the update a
    // symmetric rank-one downdate, P - (P w^T)(w P) / (w P w^T + 1 / dt).
    const ParameterVector pw = p * w.row(0).transpose();
    const double inverse_s = 1.0 / (w.row(0).dot(pw) + 1.0 / dt);
    // Each product once, written to both triangles: P stays exactly symmetric.
    for (Eigen::Index j = 0; j < pw.size(); ++j) {
      const double scaled = pw(j) * inverse_s;
      for (Eigen::Index i = j; i < pw.size(); ++i) {
        p(i, j) -= scaled * pw(i);
        p(j, i) = p(i, j);
      }
    }
  } else {
    RegressorMatrix wp = w * p;  // rows x n
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxRows, kMaxRows> s =
        wp * w.transpose();
    s.diagonal().array() += 1.0 / dt;
    const Eigen::LDLT<decltype(s)> ldlt(s);
    const RegressorMatrix k = ldlt.solve(wp);  // rows x n
    p.noalias() -= wp.transpose() * k;
    p = (0.5 * (p + p.transpose())).eval();  // rounding must not make P unsymmetric
  }

  RowVector e = w * data.estimate - filtered_torque;
  data.prediction_error_sq = e.squaredNorm();
  ParameterVector direction = model.tracking_weight * (y.transpose() * sliding) +
                              model.prediction_weight * (w.transpose() * e);
  data.estimate.noalias() -= dt * (data.gain * direction);
  ++data.updates;
  return data.estimate.allFinite();
}

}  // namespace gravitas::estimator
