#include "diagnostics/change_detector.hpp"

#include <algorithm>
#include <cmath>

namespace gravitas::diagnostics {
namespace {

void recompute(const ChangeDetectorModel& model, ChangeDetectorData& data) {
  const double n = data.samples;
  // Sums are kept relative to the first sample, so the variance does not cancel catastrophically
  // for a parameter whose spread is tiny against its mean.
  const double shifted_mean = data.baseline_sum / n;
  data.mean = data.reference + shifted_mean;
  const double variance =
      std::max(0.0, (data.baseline_sum_sq - n * shifted_mean * shifted_mean) / (n - 1.0));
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

/// Residual of `value` against the baseline: the predictive standard deviation of a new value
/// is sigma * sqrt(1 + 1/n) when the mean is itself the average of n values.
double residual(const ChangeDetectorData& data, double value) {
  const double z = (value - data.mean) / data.sigma;
  return data.self_starting ? z / std::sqrt(1.0 + 1.0 / data.samples) : z;
}

}  // namespace

double z_score(const ChangeDetectorData& data, double value) {
  if (data.state == ChangeState::kLearning || !(data.sigma > 0.0)) return 0.0;
  return (value - data.mean) / data.sigma;
}

ChangeState update(const ChangeDetectorModel& model, ChangeDetectorData& data, double value,
                   double reported_sigma, double prior_sigma) {
  if (!std::isfinite(value)) return data.state;
  if (data.samples == 0) data.self_starting = std::isfinite(prior_sigma) && prior_sigma > 0.0;
  if (data.state == ChangeState::kLearning) {
    accumulate(data, value, reported_sigma);
    if (data.self_starting) {
      data.mean = value;
      data.sigma = std::max(prior_sigma, model.relative_floor * std::abs(value));
      data.state = ChangeState::kInControl;
    } else if (data.samples >= model.baseline_cycles) {
      recompute(model, data);
      data.state = ChangeState::kInControl;
    }
    return data.state;
  }
  const double z = residual(data, value);
  data.previous_z = data.last_z;
  data.last_z = z;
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
  if (data.state == ChangeState::kInControl && std::abs(z) < 3.0 &&
      data.samples < model.max_baseline_cycles) {
    accumulate(data, value, reported_sigma);
    if (data.self_starting) {
      const double n = data.samples;
      const double shifted_mean = data.baseline_sum / n;
      data.mean = data.reference + shifted_mean;
      data.sigma = std::max(prior_sigma, model.relative_floor * std::abs(data.mean));
      // The prior is the model's pooled spread; a unit whose own spread is wider (units differ
      // in friction and stiffness, so in how noisy their estimates are) is judged by its own,
      // once enough cycles give it: the prior is a floor, never a ceiling.
      if (data.samples >= model.own_scale_after_cycles) {
        const double variance =
            std::max(0.0, (data.baseline_sum_sq - n * shifted_mean * shifted_mean) / (n - 1.0));
        data.sigma = std::max(data.sigma, std::sqrt(variance));
      }
    } else {
      recompute(model, data);
    }
  }
  return data.state;
}

}  // namespace gravitas::diagnostics
