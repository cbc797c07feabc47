// The methods' options and their validation against a device: every limit says what is wrong.
#include <cmath>
#include <stdexcept>
#include <string>

#include "estimator/calibration.hpp"
#include "estimator/gravity_polynomial.hpp"
#include "estimator/lag_filter.hpp"

namespace gravitas::estimator {

std::string_view to_string(Method method) { return method == Method::kPaper ? "paper" : "default"; }

std::optional<Method> method_from_string(std::string_view name) {
  if (name == "paper") return Method::kPaper;
  if (name == "default") return Method::kDefault;
  return std::nullopt;
}

CalibrationOptions options_for(Method method) {
  CalibrationOptions o;
  o.method = method;
  if (method == Method::kPaper) {
    o.polynomial_degree = 2;
    o.batch.refine = false;
    o.gain.attempts = 1;  // the paper ran each gain phase once
    o.gain.warmup_runs = 0;
    o.antagonism.current_a = 0.0;
    o.backlash.load_ratio = 0.0;
    o.pose_sweep.distal_pose_scaled = 0.0;  // its own offset phase moves both joints
    // Friction at two speeds, then a fixed 19 s gain phase with lambda0 = 0.2/s.
    o.friction.periods = 1;
    o.gain.soft_start_s = 3.0;
    o.gain.phase_s = 19.0;
    o.gain.min_phase_s = 19.0;
    o.gain.fit_from_s = 7.0;
    o.gain.forgetting_rate_per_s = 0.2;
    o.gain.convergence_periods = 4;
  }
  return o;
}

void validate_options(const CalibrationOptions& o, const plant::DeviceDescription& description) {
  if (o.polynomial_degree < 2 || o.polynomial_degree > kMaxPolynomialDegree ||
      o.polynomial_degree + 4 > kMaxParameters) {
    throw std::invalid_argument("calibration: polynomial_degree must be between 2 and " +
                                std::to_string(kMaxPolynomialDegree));
  }
  if (!(o.excitation.range_fraction > 0.1 && o.excitation.range_fraction < 1.0)) {
    throw std::invalid_argument("calibration: excitation.range_fraction must lie in (0.1, 1)");
  }
  if (!(o.gain.phase_s > o.gain.soft_start_s + 2.0 * o.gain.period_s) ||
      !(o.offset.phase_s > o.offset.soft_start_s + o.offset.period_s) ||
      !(o.control.move_s > 0.0) || !(o.control.stiffness_fraction > 0.0) ||
      !(o.control.sliding_bandwidth_rad_per_s > 0.0) || !(o.batch.block_s > 0.0) ||
      !(o.trace_rate_hz > 0.0) || !(o.control.tracking_weight_per_damping > 0.0)) {
    throw std::invalid_argument(
        "calibration: phase durations must cover the soft start and two periods; gains, block "
        "length, trace rate and control.tracking_weight_per_damping must be positive");
  }
  if (!(o.antagonism.current_a >= 0.0) || !(o.antagonism.max_fraction > 0.0)) {
    throw std::invalid_argument(
        "calibration: antagonism.current_a must be >= 0 and antagonism.max_fraction > 0");
  }
  if (!(o.backlash.load_ratio >= 0.0) || !(o.backlash.min_fraction >= 0.0) ||
      !(o.backlash.max_fraction >= o.backlash.min_fraction) || !(o.backlash.max_fraction <= 1.0) ||
      !(o.backlash.frequency_hz > 0.0) ||
      !(o.backlash.frequency_hz * 2.0 * description.period_s < 0.1) || o.backlash.periods < 4 ||
      !(o.backlash.margin_scaled >= 0.0)) {
    throw std::invalid_argument(
        "calibration: backlash probe: load ratio >= 0, 0 <= min fraction <= max fraction <= 1, "
        "a frequency below a twentieth of the sampling rate, at least 4 periods, margin >= 0");
  }
  if (!(std::abs(o.pose_sweep.distal_pose_scaled) < o.excitation.range_fraction) ||
      !(o.pose_sweep.soft_start_s >= 0.0) || !(o.pose_sweep.period_s > 0.0) ||
      o.pose_sweep.periods < 1) {
    throw std::invalid_argument(
        "calibration: pose_sweep: |distal_pose_scaled| below excitation.range_fraction (0: "
        "off), soft start >= 0, period > 0, at least 1 period");
  }
  if (!std::isfinite(o.gain.fit_from_s) ||
      !(o.gain.fit_from_s + o.gain.period_s <= o.gain.phase_s)) {
    throw std::invalid_argument(
        "calibration: gain.fit_from_s must leave at least one gain period of the gain phase to "
        "fit");
  }
  if (!(o.gain.min_phase_s >= o.gain.soft_start_s + o.gain.period_s) ||
      !(o.gain.min_phase_s <= o.gain.phase_s) || !(o.gain.forgetting_rate_per_s >= 0.0) ||
      o.gain.convergence_periods < 1 ||
      std::llround(o.gain.period_s / description.period_s) % 2 != 0) {
    throw std::invalid_argument(
        "calibration: gain.min_phase_s must lie between the soft start plus one period and "
        "gain.phase_s, gain.forgetting_rate_per_s must be >= 0, gain.convergence_periods >= 1, "
        "and gain.period_s an even number of samples");
  }
  if (o.friction.periods < 0 || o.friction.periods > 10 || !(o.friction.slow_period_s > 0.0) ||
      !(o.friction.fast_period_s > 0.0) || !(o.friction.soft_start_s >= 0.0)) {
    throw std::invalid_argument(
        "calibration: friction.periods must be between 0 and 10, its periods positive and its "
        "soft start >= 0");
  }
  if (o.gain.warmup_runs < 0 || o.gain.warmup_runs > 3) {
    throw std::invalid_argument("calibration: gain.warmup_runs must be between 0 and 3");
  }
  if (o.gain.attempts < 1 || o.gain.attempts > 5) {
    throw std::invalid_argument("calibration: gain.attempts must be between 1 and 5");
  }
  if (!(o.self_test.stuck_samples >= 10.0) || !(o.self_test.stuck_band_v > 0.0) ||
      !(o.self_test.stall_travel_scaled > 0.0)) {
    throw std::invalid_argument(
        "calibration: self_test.stuck_samples must be at least 10, self_test.stuck_band_v and "
        "self_test.stall_travel_scaled positive");
  }
  // The gain phase adds a Coulomb column to the law when there is no friction phase.
  o.control.law.validate(o.polynomial_degree + 3 + (o.friction.periods == 0 ? 1 : 0));
  (void)LagFilterModel::make(o.control.regressor_filter_omega_rad_per_s,
                             o.control.regressor_filter_stages, description.period_s);
}

}  // namespace gravitas::estimator
