#include "daemon/store/drift.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace gravitas::daemon::store {

namespace {

constexpr double kSecondsPerDay = 86400.0;
constexpr double kZ95 = 1.959963984540054;

struct NameEntry {
  DriftParameter parameter;
  std::string_view name;
  std::string_view field;
};

constexpr NameEntry kNames[] = {
    {DriftParameter::kGain, "gain", "gain_deg_per_v"},
    {DriftParameter::kOffset, "offset", "offset_deg"},
    {DriftParameter::kGravityMoment, "gravity_moment", "gravity_moment_n_m"},
    {DriftParameter::kInertia, "inertia", "inertia_kg_m2"},
    {DriftParameter::kCoulomb, "coulomb", "coulomb_friction_n_m"},
    {DriftParameter::kViscous, "viscous", "viscous_friction_n_m_s_per_rad"},
    {DriftParameter::kResidual, "residual", "torque_residual_rms_n_m"},
};

const NameEntry& entry(DriftParameter parameter) {
  for (const auto& candidate : kNames) {
    if (candidate.parameter == parameter) {
      return candidate;
    }
  }
  throw std::invalid_argument("drift parameter " + std::to_string(static_cast<int>(parameter)) +
                              " has no name");
}

std::pair<double, double> mean_and_std(const std::vector<double>& values) {
  if (values.empty()) {
    return {estimator::kNotAvailable, estimator::kNotAvailable};
  }
  double sum = 0.0;
  for (const double value : values) {
    sum += value;
  }
  const double mean = sum / static_cast<double>(values.size());
  if (values.size() < 2) {
    return {mean, estimator::kNotAvailable};
  }
  double squares = 0.0;
  for (const double value : values) {
    squares += (value - mean) * (value - mean);
  }
  return {mean, std::sqrt(squares / static_cast<double>(values.size() - 1))};
}

}  // namespace

std::string_view drift_parameter_name(DriftParameter parameter) { return entry(parameter).name; }

std::string_view drift_parameter_field(DriftParameter parameter) { return entry(parameter).field; }

DriftParameter parse_drift_parameter(std::string_view name) {
  for (const auto& candidate : kNames) {
    if (candidate.name == name || candidate.field == name) {
      return candidate.parameter;
    }
  }
  throw std::invalid_argument("unknown parameter '" + std::string(name) +
                              "' (expected gain, offset, gravity_moment, inertia, coulomb, "
                              "viscous or residual)");
}

DriftAccumulator::DriftAccumulator(std::string device_id, int joint, DriftParameter parameter,
                                   DriftSettings settings)
    : settings_(settings) {
  if (settings.baseline_cycles < 1) {
    throw std::invalid_argument("drift: the baseline needs at least one cycle");
  }
  trend_.device_id = std::move(device_id);
  trend_.joint = joint;
  trend_.parameter = parameter;
  baseline_values_.reserve(static_cast<std::size_t>(settings.baseline_cycles));
}

void DriftAccumulator::add(double time_unix_s, double value, double ci95_half_width,
                           CycleId cycle) {
  if (!std::isfinite(value) || !std::isfinite(time_unix_s)) {
    return;
  }
  if (trend_.count == 0) {
    trend_.first_unix_s = time_unix_s;
    t0_unix_s_ = time_unix_s;
  }
  ++trend_.count;
  const double n = trend_.count;
  const double t_days = (time_unix_s - t0_unix_s_) / kSecondsPerDay;
  const double d_t = t_days - mean_t_;
  mean_t_ += d_t / n;
  const double d_x = value - mean_x_;
  mean_x_ += d_x / n;
  m_tt_ += d_t * (t_days - mean_t_);
  m_xx_ += d_x * (value - mean_x_);
  m_tx_ += d_t * (value - mean_x_);

  trend_.latest = value;
  trend_.latest_ci95_half_width = ci95_half_width;
  trend_.latest_unix_s = time_unix_s;
  trend_.latest_cycle = cycle;

  if (!baseline_closed_) {
    baseline_values_.push_back(value);
    if (std::isfinite(ci95_half_width)) {
      baseline_ci_sum_ += ci95_half_width;
      ++baseline_ci_count_;
    }
    trend_.baseline_until_unix_s = time_unix_s;
    if (static_cast<int>(baseline_values_.size()) == settings_.baseline_cycles) {
      close_baseline();
    }
    return;
  }
  update_cusum(time_unix_s, value);
}

void DriftAccumulator::close_baseline() {
  baseline_closed_ = true;
  const auto [mean, std] = mean_and_std(baseline_values_);
  trend_.baseline = mean;
  trend_.baseline_std = std;
  trend_.baseline_count = static_cast<int>(baseline_values_.size());
  if (std::isfinite(std) && std > 0.0) {
    cusum_sigma_ = std;
  } else if (baseline_ci_count_ > 0 && baseline_ci_sum_ > 0.0) {
    cusum_sigma_ = baseline_ci_sum_ / baseline_ci_count_ / kZ95;
  }
}

void DriftAccumulator::update_cusum(double time_unix_s, double value) {
  if (!std::isfinite(cusum_sigma_)) {
    return;
  }
  const double z = (value - trend_.baseline) / cusum_sigma_;
  const auto step = [&](double& sum, double& started_unix_s, double increment) {
    const bool was_zero = sum == 0.0;
    sum = std::max(0.0, sum + increment - settings_.cusum_k);
    if (sum == 0.0) {
      started_unix_s = estimator::kNotAvailable;
    } else if (was_zero) {
      started_unix_s = time_unix_s;
    }
  };
  step(cusum_up_, up_start_unix_s_, z);
  step(cusum_down_, down_start_unix_s_, -z);
}

DriftTrend DriftAccumulator::finish() const {
  DriftTrend trend = trend_;
  if (!baseline_closed_) {
    const auto [mean, std] = mean_and_std(baseline_values_);
    trend.baseline = mean;
    trend.baseline_std = std;
    trend.baseline_count = static_cast<int>(baseline_values_.size());
  }
  if (trend.count == 0) {
    return trend;
  }
  trend.change = trend.latest - trend.baseline;
  const double n_baseline = trend.baseline_count;
  if (std::isfinite(trend.baseline_std) && trend.baseline_std > 0.0) {
    trend.noise = trend.baseline_std * std::sqrt(1.0 + 1.0 / n_baseline);
  } else if (std::isfinite(trend.latest_ci95_half_width)) {
    const double latest_sigma = trend.latest_ci95_half_width / kZ95;
    const double baseline_sigma = baseline_ci_count_ > 0 ? baseline_ci_sum_ / baseline_ci_count_ /
                                                               kZ95 / std::sqrt(n_baseline)
                                                         : 0.0;
    trend.noise = std::hypot(latest_sigma, baseline_sigma);
  }
  if (std::isfinite(trend.noise) && trend.noise > 0.0) {
    trend.z = trend.change / trend.noise;
    trend.beyond_noise = std::abs(trend.z) > settings_.threshold_sigma;
  }
  if (trend.beyond_noise) {
    const bool up = trend.change > 0.0;
    const double sum = up ? cusum_up_ : cusum_down_;
    const double start = up ? up_start_unix_s_ : down_start_unix_s_;
    if (sum > settings_.cusum_h && std::isfinite(start)) {
      trend.drifting = true;
      trend.drift_onset_unix_s = start;
    }
  }
  if (trend.count >= 2 && m_tt_ > 0.0) {
    trend.slope_per_day = m_tx_ / m_tt_;
    if (trend.count >= 3) {
      const double residual_variance =
          std::max(0.0, m_xx_ - m_tx_ * m_tx_ / m_tt_) / (trend.count - 2);
      trend.slope_stderr_per_day = std::sqrt(residual_variance / m_tt_);
    }
  }
  return trend;
}

}  // namespace gravitas::daemon::store
