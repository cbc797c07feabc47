#include "estimator/lag_filter.hpp"

#include <cmath>
#include <stdexcept>

namespace gravitas::estimator {

LagFilterModel LagFilterModel::make(double omega_rad_per_s, int stages, double dt_s) {
  if (!(omega_rad_per_s > 0.0) || !(dt_s > 0.0) || stages < 2 || stages > kMaxLagStages) {
    throw std::invalid_argument("lag filter: need omega > 0, dt > 0 and 2 <= stages <= 4");
  }
  LagFilterModel m;
  m.omega_rad_per_s = omega_rad_per_s;
  m.stages = stages;
  m.dt_s = dt_s;
  m.gain = 1.0 - std::exp(-omega_rad_per_s * dt_s);
  return m;
}

void reset(const LagFilterModel& model, LagFilterData& data,
           const Eigen::Ref<const Eigen::VectorXd>& inputs) {
  data.channels = static_cast<int>(inputs.size());
  for (int c = 0; c < data.channels; ++c) {
    for (int k = 0; k < model.stages; ++k) {
      data.state[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] = inputs(c);
    }
  }
  data.initialised = true;
}

void step(const LagFilterModel& model, LagFilterData& data,
          const Eigen::Ref<const Eigen::VectorXd>& inputs) {
  if (!data.initialised) {
    reset(model, data, inputs);
    return;
  }
  const double g = model.gain;
  for (int c = 0; c < data.channels; ++c) {
    auto& x = data.state[static_cast<std::size_t>(c)];
    double previous = inputs(c);
    for (int k = 0; k < model.stages; ++k) {
      auto& xk = x[static_cast<std::size_t>(k)];
      xk += g * (previous - xk);
      previous = xk;
    }
  }
}

double output_rate(const LagFilterModel& model, const LagFilterData& data, int channel,
                   double input) {
  const auto& x = data.state[static_cast<std::size_t>(channel)];
  const auto n = static_cast<std::size_t>(model.stages);
  const double before = n >= 2 ? x[n - 2] : input;
  return model.omega_rad_per_s * (before - x[n - 1]);
}

double output_acceleration(const LagFilterModel& model, const LagFilterData& data, int channel,
                           double input) {
  const auto& x = data.state[static_cast<std::size_t>(channel)];
  const auto n = static_cast<std::size_t>(model.stages);
  const double before2 = n >= 3 ? x[n - 3] : input;
  const double w = model.omega_rad_per_s;
  return w * w * (before2 - 2.0 * x[n - 2] + x[n - 1]);
}

}  // namespace gravitas::estimator
