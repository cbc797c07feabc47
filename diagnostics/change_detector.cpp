#include "diagnostics/change_detector.hpp"

#include <algorithm>
#include <cmath>

#include "diagnostics/student_t.hpp"

namespace gravitas::diagnostics {
namespace {

/// Sum of the baseline's squared deviations from its mean. The sums are kept relative to the
/// first sample, so this does not cancel catastrophically for a parameter whose spread is tiny
/// against its mean.
double squared_deviations(const ChangeDetectorData& data) {
  const double n = data.samples;
  const double shifted_mean = data.baseline_sum / n;
  return std::max(0.0, data.baseline_sum_sq - n * shifted_mean * shifted_mean);
}

void recompute(const ChangeDetectorModel& model, ChangeDetectorData& data) {
  const double n = data.samples;
  data.mean = data.reference + data.baseline_sum / n;
  const double variance = squared_deviations(data) / (n - 1.0);
  // The scale is the spread between cycles. The estimator's own interval is only a fallback for
  // a degenerate (zero) spread: it also carries the estimator's constant bias, which does not
  // vary between cycles, and is far wider than the spread (measured: gain interval +/-0.05 deg/V
  // against a cycle-to-cycle spread of 0.0004 deg/V on two-link).
  const double reported =
      data.reported_sigma_count > 0 ? data.reported_sigma_sum / data.reported_sigma_count : 0.0;
  const double spread = (1.0 + 1.0 / std::sqrt(2.0 * (n - 1.0))) * std::sqrt(variance);
  data.sigma = std::max(
      {spread > 0.0 ? spread : reported, model.relative_floor * std::abs(data.mean), 1e-300});
}

void accumulate(ChangeDetectorData& data, double value, double reported_sigma) {
  if (data.samples == 0) data.reference = value;
  ++data.samples;
  const double x = value - data.reference;
  data.baseline_sum += x;
  data.baseline_sum_sq += x * x;
  if (std::isfinite(reported_sigma) && reported_sigma > 0.0) {
    data.reported_sigma_sum += reported_sigma;
    ++data.reported_sigma_count;
  }
}

void raise(ChangeDetectorData& data, ChangeState state, const char* rule, double value,
           double threshold) {
  if (state <= data.state && data.state != ChangeState::kInControl) return;
  data.state = state;
  data.rule = rule;
  data.rule_value = value;
  data.rule_threshold = threshold;
}

/// Residual of `value` against the baseline in units of `sigma`: the predictive standard
/// deviation of a new value is sigma * sqrt(1 + 1/n) when the mean is itself the average of n
/// values.
double deviation(const ChangeDetectorData& data, double value) {
  const double z = (value - data.mean) / data.sigma;
  return data.self_starting ? z / std::sqrt(1.0 + 1.0 / data.samples) : z;
}

/// The detection statistic: the residual against the posterior scale, a Student's t with
/// prior_dof + n - 1 degrees of freedom, as a standard normal deviate (change_detector.hpp).
double detection_z(const ChangeDetectorData& data, double value) {
  if (!data.self_starting || data.prior_dof >= 1e6) return deviation(data, value);
  const double n = data.samples;
  const double ss = squared_deviations(data);
  const double dof = data.prior_dof + n - 1.0;
  const double scale = std::sqrt((data.prior_dof * data.prior_sigma * data.prior_sigma + ss) / dof);
  const double t = (value - data.mean) / (scale * std::sqrt(1.0 + 1.0 / n));
  return student_t_as_normal(t, dof);
}

}  // namespace

double z_score(const ChangeDetectorData& data, double value) {
  if (data.state == ChangeState::kLearning || !(data.sigma > 0.0)) return 0.0;
  return (value - data.mean) / data.sigma;
}

ChangeState update(const ChangeDetectorModel& model, ChangeDetectorData& data, double value,
                   double reported_sigma, PriorScale prior) {
  if (!std::isfinite(value)) return data.state;
  if (data.samples == 0) {
    data.self_starting = std::isfinite(prior.sigma) && prior.sigma > 0.0;
    if (data.self_starting) {
      data.prior_sigma = std::max(prior.sigma, model.relative_floor * std::abs(value));
      data.prior_dof = prior.dof > 0.0 ? prior.dof : std::numeric_limits<double>::infinity();
    }
  }
  if (data.state == ChangeState::kLearning) {
    accumulate(data, value, reported_sigma);
    if (data.self_starting) {
      data.mean = value;
      data.sigma = data.prior_sigma;
      data.state = ChangeState::kInControl;
    } else if (data.samples >= model.baseline_cycles) {
      recompute(model, data);
      data.state = ChangeState::kInControl;
    }
    return data.state;
  }
  const double z = detection_z(data, value);
  data.previous_z = data.last_z;
  data.last_z = z;
  data.last_deviation = deviation(data, value);
  data.cusum_up = std::max(0.0, data.cusum_up + z - model.cusum_k);
  data.cusum_down = std::max(0.0, data.cusum_down - z - model.cusum_k);
  const double cusum = std::max(data.cusum_up, data.cusum_down);
  const bool alarmed = data.state == ChangeState::kWarn || data.state == ChangeState::kAlarm;
  if (alarmed) {
    data.quiet_cycles = std::abs(z) < model.clear_z ? data.quiet_cycles + 1 : 0;
    if (data.quiet_cycles >= model.clear_cycles) {
      data.state = ChangeState::kInControl;
      data.cusum_up = data.cusum_down = 0.0;
      data.quiet_cycles = 0;
      data.rule.clear();
      return data.state;
    }
  }
  if (std::abs(z) >= model.jump_error_z) {
    raise(data, ChangeState::kAlarm, "jump", std::abs(z), model.jump_error_z);
  } else if (cusum >= model.cusum_error) {
    raise(data, ChangeState::kAlarm, "cusum", cusum, model.cusum_error);
  } else if (std::abs(z) >= model.jump_warn_z) {
    raise(data, ChangeState::kWarn, "jump", std::abs(z), model.jump_warn_z);
  } else if (std::abs(z) >= model.pair_z && std::abs(data.previous_z) >= model.pair_z &&
             (z > 0.0) == (data.previous_z > 0.0)) {
    raise(data, ChangeState::kWarn, "pair", std::min(std::abs(z), std::abs(data.previous_z)),
          model.pair_z);
  } else if (cusum >= model.cusum_warn) {
    raise(data, ChangeState::kWarn, "cusum", cusum, model.cusum_warn);
  }
  if (data.state == ChangeState::kInControl && std::abs(z) < model.absorb_z &&
      data.samples < model.max_baseline_cycles) {
    accumulate(data, value, reported_sigma);
    if (data.self_starting) {
      const double n = data.samples;
      const double shifted_mean = data.baseline_sum / n;
      data.mean = data.reference + shifted_mean;
      data.sigma = data.prior_sigma;
      // The scale isolation and trends divide by: the prior is a floor, never a ceiling, once a
      // unit's own spread is known well enough (detection uses the posterior, detection_z).
      if (data.samples >= model.own_scale_after_cycles) {
        const double variance = squared_deviations(data) / (n - 1.0);
        data.sigma = std::max(data.sigma, std::sqrt(variance));
      }
    } else {
      recompute(model, data);
    }
  }
  return data.state;
}

}  // namespace gravitas::diagnostics
