#pragma once
// Trend of one calibration parameter over the history of one joint: baseline, latest value,
// change, slope per day, whether the change is beyond the parameter's noise, and when a drift
// began. This answers the maintenance question "when did joint 2's gain start to drift?"; the
// diagnostics library makes the actual health decisions.
//
// Only converged results enter a trend: an unconverged estimate says nothing about drift.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/store/records.hpp"

namespace gravitas::daemon::store {

enum class DriftParameter : std::uint8_t {
  kGain,           ///< "gain": gain_deg_per_v
  kOffset,         ///< "offset": offset_deg
  kGravityMoment,  ///< "gravity_moment": gravity_moment_n_m
  kInertia,        ///< "inertia": inertia_kg_m2
  kCoulomb,        ///< "coulomb": coulomb_friction_n_m
  kViscous,        ///< "viscous": viscous_friction_n_m_s_per_rad
  kResidual,       ///< "residual": torque_residual_rms_n_m
};

inline constexpr DriftParameter kAllDriftParameters[] = {
    DriftParameter::kGain,    DriftParameter::kOffset,  DriftParameter::kGravityMoment,
    DriftParameter::kInertia, DriftParameter::kCoulomb, DriftParameter::kViscous,
    DriftParameter::kResidual};

[[nodiscard]] std::string_view drift_parameter_name(DriftParameter parameter);
/// The calibration JSON key of the parameter, e.g. "gain_deg_per_v".
[[nodiscard]] std::string_view drift_parameter_field(DriftParameter parameter);
/// Accepts the short name or the JSON key; throws std::invalid_argument listing the names.
[[nodiscard]] DriftParameter parse_drift_parameter(std::string_view name);

struct DriftSettings {
  /// The first N converged cycles of the window define the healthy baseline.
  int baseline_cycles = 20;
  /// The mean of the last N converged cycles is compared with the baseline: one noisy cycle
  /// neither hides nor fakes a persistent change.
  int recent_cycles = 5;
  /// |recent - baseline| > threshold_sigma * noise is "beyond noise".
  double threshold_sigma = 3.0;
  /// Two-sided CUSUM on the baseline-standardised values with reference k and decision interval
  /// h (in baseline standard deviations), evaluated at the end of the window: a drift is reported
  /// when the recent mean is beyond noise and the CUSUM in that direction ends above h. Where it
  /// last left zero is the maximum-likelihood start of a persistent shift. k = 1 suits shifts
  /// of about two standard deviations and keeps pre-change excursions short, so a step's onset
  /// is placed within a few cycles; a slow ramp's onset lags to where it crosses about one.
  double cusum_k = 1.0;
  double cusum_h = 5.0;
};

struct DriftTrend {
  std::string device_id{};
  int joint = 0;
  DriftParameter parameter = DriftParameter::kGain;
  int count = 0;  ///< converged results with a finite value
  double first_unix_s = estimator::kNotAvailable;
  int baseline_count = 0;
  double baseline = estimator::kNotAvailable;      ///< mean of the baseline cycles
  double baseline_std = estimator::kNotAvailable;  ///< their sample standard deviation
  double baseline_until_unix_s = estimator::kNotAvailable;
  double latest = estimator::kNotAvailable;
  double latest_ci95_half_width = estimator::kNotAvailable;  ///< NaN for parameters without CI
  double latest_unix_s = estimator::kNotAvailable;
  CycleId latest_cycle = 0;
  int recent_count = 0;
  double recent = estimator::kNotAvailable;  ///< mean of the last recent_count values
  double change = estimator::kNotAvailable;  ///< recent - baseline
  /// Cycle-to-cycle noise of the parameter: the larger of baseline_std and the whole window's
  /// successive-difference estimate (sqrt of the mean squared successive difference / 2, which a
  /// slow drift barely inflates), so a short, lucky baseline cannot make ordinary noise look
  /// like drift.
  double sigma = estimator::kNotAvailable;
  /// Standard deviation of `change` without drift: sigma * sqrt(1/n_recent + 1/n_baseline);
  /// from the estimator's intervals when sigma is unknown (fewer than two cycles) or zero.
  double noise = estimator::kNotAvailable;
  double z = estimator::kNotAvailable;  ///< change / noise
  bool beyond_noise = false;
  double slope_per_day = estimator::kNotAvailable;  ///< least squares over the whole window
  double slope_stderr_per_day = estimator::kNotAvailable;
  /// Beyond noise now, with a CUSUM confirming a persistent shift.
  bool drifting = false;
  /// When drifting: the time of the first cycle of the shift (where the CUSUM last left zero).
  std::optional<double> drift_onset_unix_s{};
};

/// Streams one (device, joint, parameter) series in time order into a DriftTrend.
class DriftAccumulator {
 public:
  DriftAccumulator(std::string device_id, int joint, DriftParameter parameter,
                   DriftSettings settings);

  /// Adds one converged result; a non-finite `value` is skipped. `ci95_half_width` may be NaN.
  /// Precondition: times do not decrease.
  void add(double time_unix_s, double value, double ci95_half_width, CycleId cycle);
  [[nodiscard]] DriftTrend finish() const;
  [[nodiscard]] DriftParameter parameter() const { return trend_.parameter; }

 private:
  void close_baseline();
  void update_cusum(double time_unix_s, double value);

  DriftTrend trend_;
  DriftSettings settings_;
  std::vector<double> baseline_values_;
  double baseline_ci_sum_ = 0.0;
  int baseline_ci_count_ = 0;
  // The last recent_cycles values and interval half-widths, as a ring.
  std::vector<double> recent_values_;
  std::vector<double> recent_ci_;
  std::size_t recent_next_ = 0;
  double cusum_sigma_ = estimator::kNotAvailable;
  double previous_value_ = estimator::kNotAvailable;
  double successive_squares_ = 0.0;
  bool baseline_closed_ = false;
  // Welford-style running moments of (t, x), t in days since the first point.
  double t0_unix_s_ = 0.0;
  double mean_t_ = 0.0;
  double mean_x_ = 0.0;
  double m_tt_ = 0.0;
  double m_xx_ = 0.0;
  double m_tx_ = 0.0;
  double cusum_up_ = 0.0;
  double cusum_down_ = 0.0;
  double up_start_unix_s_ = estimator::kNotAvailable;
  double down_start_unix_s_ = estimator::kNotAvailable;
};

}  // namespace gravitas::daemon::store
