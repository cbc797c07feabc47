#include "diagnostics/change_detector.hpp"

#include <algorithm>
#include <cmath>

namespace gravitas::diagnostics {
namespace {

void recompute(const ChangeDetectorModel& model, ChangeDetectorData& data) {
  const double n = data.samples;
  data.mean = data.baseline_sum / n;
  const double variance =
      std::max(0.0, (data.baseline_sum_sq - n * data.mean * data.mean) / (n - 1.0));
  const double reported =
      data.reported_sigma_count > 0 ? data.reported_sigma_sum / data.reported_sigma_count : 0.0;
  const double widen = 1.0 + 1.0 / std::sqrt(2.0 * (n - 1.0));
  data.sigma = std::max(
      {widen * std::sqrt(variance), reported, model.relative_floor * std::abs(data.mean), 1e-300});
}

void accumulate(ChangeDetectorData& data, double value, double reported_sigma) {
  ++data.samples;
  data.baseline_sum += value;
  data.baseline_sum_sq += value * value;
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

}  // namespace

double z_score(const ChangeDetectorData& data, double value) {
  if (data.state == ChangeState::kLearning || !(data.sigma > 0.0)) return 0.0;
  return (value - data.mean) / data.sigma;
}

ChangeState update(const ChangeDetectorModel& model, ChangeDetectorData& data, double value,
                   double reported_sigma) {
  if (!std::isfinite(value)) return data.state;
  if (data.state == ChangeState::kLearning) {
    accumulate(data, value, reported_sigma);
    if (data.samples >= model.baseline_cycles) {
      recompute(model, data);
      data.state = ChangeState::kInControl;
    }
    return data.state;
  }
  const double z = (value - data.mean) / data.sigma;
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
    recompute(model, data);
  }
  return data.state;
}

}  // namespace gravitas::diagnostics
