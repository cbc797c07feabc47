#include "estimator/composite_adaptive.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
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

namespace {

// One moving joint (every gain phase): the lemma's solve is a division and the information
// update a symmetric rank-one downdate, P' = c P - (c P w^T)(c w P) / (c w P w^T + 1 / dt) with
// c = 1 / (1 - lambda dt). Written as plain loops over the n x n gain: Eigen's general
// matrix-vector kernels for these small run-time sizes cost several times the arithmetic, and
// this runs at 1 kHz. Each product is formed once and written to both triangles, so P stays
// exactly symmetric. N > 0 fixes the parameter count at compile time (the loops unroll: the
// degree-4 and degree-2 gain phases, with and without the Coulomb column); N = 0 takes it from
// the data. Every N computes the same numbers: only the loop bounds differ.
template <int N>
bool update_one_row(const CompositeAdaptiveModel& model, CompositeAdaptiveData& data, double lambda,
                    const RegressorMatrix& y, double sliding, const RegressorMatrix& w,
                    double filtered_torque) {
  const double dt = model.dt_s;
  const std::size_t n =
      N > 0 ? static_cast<std::size_t>(N) : static_cast<std::size_t>(data.estimate.size());
  // Column-major n x n storage: with N fixed the stride is a constant and the loops unroll.
  double* const p = data.gain.data();
  double* const a = data.estimate.data();
  const double* const wr = w.data();  // one row: the stride between entries is w.rows() == 1
  const double* const yr = y.data();
  const double c = 1.0 / (1.0 - lambda * dt);
  std::array<double, kMaxParameters> pw{};
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < n; ++i) pw[i] += p[i + j * n] * wr[j];
  }
  double wpw = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    pw[i] *= c;
    wpw += wr[i] * pw[i];
  }
  const double inverse_s = 1.0 / (wpw + 1.0 / dt);
  for (std::size_t j = 0; j < n; ++j) {
    const double scaled = pw[j] * inverse_s;
    for (std::size_t i = j; i < n; ++i) {
      const double v = c * p[i + j * n] - scaled * pw[i];
      p[i + j * n] = v;
      p[j + i * n] = v;
    }
  }
  double prediction = -filtered_torque;
  for (std::size_t i = 0; i < n; ++i) prediction += wr[i] * a[i];
  data.prediction_error_sq = prediction * prediction;
  std::array<double, kMaxParameters> direction{};
  for (std::size_t i = 0; i < n; ++i) {
    direction[i] =
        model.tracking_weight * yr[i] * sliding + model.prediction_weight * wr[i] * prediction;
  }
  std::array<double, kMaxParameters> step{};
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < n; ++i) step[i] += p[i + j * n] * direction[j];
  }
  double check = 0.0;  // NaN or infinite if any estimate is
  for (std::size_t i = 0; i < n; ++i) {
    a[i] -= dt * step[i];
    check += a[i] * 0.0;
  }
  const bool finite = check == 0.0;
  ++data.updates;
  return finite;
}

}  // namespace

bool update(const CompositeAdaptiveModel& model, CompositeAdaptiveData& data,
            const RegressorMatrix& y, const RowVector& sliding, const RegressorMatrix& w,
            const RowVector& filtered_torque) {
  const bool one_row = w.rows() == 1 && y.rows() == 1;
  bool finite = true;
  if (one_row) {
    // Eigen's allFinite on these run-time sizes cost a fifth of the step, a test and branch per
    // entry a tenth: x * 0 is 0 for finite x and NaN otherwise, so one sum tests them all.
    const double* const yr = y.data();  // one row: consecutive entries
    const double* const wr = w.data();
    double check = sliding(0) * 0.0 + filtered_torque(0) * 0.0;
    for (Eigen::Index i = 0; i < w.cols(); ++i) check += yr[i] * 0.0 + wr[i] * 0.0;
    finite = check == 0.0;
  } else {
    finite = y.allFinite() && sliding.allFinite() && w.allFinite() && filtered_torque.allFinite();
  }
  if (!finite) return false;
  const double dt = model.dt_s;
  const double norm = data.gain.norm();
  const double lambda =
      std::max(0.0, model.forgetting_rate_per_s * (1.0 - norm / model.gain_bound));
  data.forgetting_per_s = lambda;

  // P^-1 <- (1 - lambda dt) P^-1 + dt W^T W, through the inversion lemma.
  if (one_row) {
    switch (data.estimate.size()) {
      case 5:
        return update_one_row<5>(model, data, lambda, y, sliding(0), w, filtered_torque(0));
      case 6:
        return update_one_row<6>(model, data, lambda, y, sliding(0), w, filtered_torque(0));
      case 7:
        return update_one_row<7>(model, data, lambda, y, sliding(0), w, filtered_torque(0));
      case 8:  // the default: degree 4 with the Coulomb column
        return update_one_row<8>(model, data, lambda, y, sliding(0), w, filtered_torque(0));
      default:
        return update_one_row<0>(model, data, lambda, y, sliding(0), w, filtered_torque(0));
    }
  }
  ParameterMatrix& p = data.gain;
  p /= 1.0 - lambda * dt;
  RegressorMatrix wp = w * p;  // rows x n
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxRows, kMaxRows> s =
      wp * w.transpose();
  s.diagonal().array() += 1.0 / dt;
  const Eigen::LDLT<decltype(s)> ldlt(s);
  const RegressorMatrix k = ldlt.solve(wp);  // rows x n
  p.noalias() -= wp.transpose() * k;
  p = (0.5 * (p + p.transpose())).eval();  // rounding must not make P unsymmetric

  RowVector e = w * data.estimate - filtered_torque;
  data.prediction_error_sq = e.squaredNorm();
  ParameterVector direction = model.tracking_weight * (y.transpose() * sliding) +
                              model.prediction_weight * (w.transpose() * e);
  data.estimate.noalias() -= dt * (data.gain * direction);
  ++data.updates;
  return data.estimate.allFinite();
}

}  // namespace gravitas::estimator
