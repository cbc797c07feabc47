#pragma once
// Sequential change detection on one scalar stream (one feature of one joint), in units of its
// healthy spread.
//
// Why these rules: a calibration cycle is an independent, roughly Gaussian measurement of a
// parameter that should not move. Slow drifts are best caught by a two-sided CUSUM (Page), which
// is optimal for a persistent mean shift; steps must be caught within two cycles, which a CUSUM
// tuned for a low false-alarm rate is too slow for, so two Shewhart-type rules run beside it: a
// single large jump, and two consecutive large deviations of the same sign. Thresholds and their
// false-alarm rates are in docs/DIAGNOSTICS.md and are checked by simulation in
// tests/diagnostics.
//
// Self-starting (Hawkins 1987): the cycle-to-cycle spread sigma of a feature is a property of
// the device model and its noise, measured offline over many units and shipped with the model
// (the prior scale). With n cycles absorbed into the baseline, the standardised recursive
// residual of the next one,
//   z = (x - mean_n) / (sigma * sqrt(1 + 1/n)),
// is exactly N(0, 1) for an in-control Gaussian stream of spread sigma, whatever n is: the rules
// run on it from the second cycle, with the false-alarm rates of a known baseline. A cycle with
// |z| >= absorb_z or any alarm is not absorbed, so a change inside the learning window ends the
// window there: the baseline stays the segment before the change. In-control cycles keep refining
// the mean.
//
// Units differ in their spread as well as their mean. The prior scale therefore comes with
// degrees of freedom (measured with it: how much the units' own spreads scatter about the
// model's), and the unit's variance has the conjugate scaled-inverse-chi-squared prior. After n
// absorbed cycles with sum of squared deviations SS, the posterior scale is
//   s_n^2 = (dof_prior sigma^2 + SS) / (dof_prior + n - 1),
// and the next cycle's residual (x - mean_n) / (s_n sqrt(1 + 1/n)) is Student's t with
// dof_prior + n - 1 degrees of freedom; the rules run on it mapped to a standard normal deviate
// (diagnostics/student_t.hpp), so their false-alarm arithmetic holds for every unit, not only
// for the average one. A noisier unit is judged by its own spread from its first cycles on, with
// exactly the caution its few cycles warrant.
// Without a prior scale (a device model nobody measured) the spread must be learned too: the
// first baseline_cycles cycles are averaged before detection starts.

#include <cstdint>
#include <limits>
#include <string>

namespace gravitas::diagnostics {

struct ChangeDetectorModel {
  /// Without a prior scale: healthy cycles averaged before detection starts.
  int baseline_cycles = 20;
  /// In-control cycles (|z| < 3) keep refining the baseline up to this many samples, so that the
  /// small-sample error of the first baseline does not drive the CUSUM into false alarms.
  int max_baseline_cycles = 200;
  /// With a prior scale: from this many absorbed cycles on, the scale used for isolation and
  /// trends (ChangeDetectorData::sigma) is the unit's own sample spread where it is wider than
  /// the prior (at 20 cycles it is known to +/-16 %). Detection uses the posterior scale.
  int own_scale_after_cycles = 20;
  double relative_floor = 2e-5;  ///< sigma never below this fraction of |baseline mean|
  double cusum_k = 0.75;         ///< CUSUM reference value, sigma
  double cusum_warn = 10.0;      ///< CUSUM level that opens a WARN, sigma
  double cusum_error = 20.0;     ///< CUSUM level that escalates to ERROR, sigma
  double jump_warn_z = 4.5;      ///< one-cycle deviation that opens a WARN, sigma
  double jump_error_z = 6.0;     ///< one-cycle deviation that escalates to ERROR, sigma
  double pair_z = 3.5;           ///< two consecutive same-sign deviations: WARN, sigma
  /// A cycle enters the baseline only while the stream is in control and |z| is below this:
  /// the jump rule's WARN level, so what raises or holds an alarm never enters. Lower gates
  /// (3 sigma) starve the scale of a noisy unit of its own large-but-healthy cycles, keep it
  /// too small and feed the CUSUM (measured: 4x the false alarms of units with scattered spreads).
  double absorb_z = 4.5;
  double clear_z = 2.0;  ///< |z| below this for clear_cycles clears an alarm
  int clear_cycles = 5;
};

/// The model's measured scale of a stream: its cycle-to-cycle spread `sigma` (in the value's
/// unit) and the degrees of freedom `dof` of a unit's own spread about it (infinite: every unit
/// has exactly this spread). No finite positive sigma: no prior, the spread is learned.
struct PriorScale {
  double sigma = std::numeric_limits<double>::quiet_NaN();
  double dof = std::numeric_limits<double>::infinity();
};

/// Where a stream stands.
enum class ChangeState : std::uint8_t { kLearning, kInControl, kWarn, kAlarm };

/// Running state of one stream. Plain data, updated by update().
struct ChangeDetectorData {
  int samples = 0;         ///< baseline samples so far
  double reference = 0.0;  ///< first sample: the sums below are of value - reference
  double baseline_sum = 0.0;
  double baseline_sum_sq = 0.0;
  double reported_sigma_sum = 0.0;
  int reported_sigma_count = 0;
  double mean = 0.0;   ///< baseline mean, once learned
  double sigma = 0.0;  ///< effective spread, once learned (the prior scale when there is one)
  bool self_starting = false;  ///< detection on recursive residuals against a prior scale
  double cusum_up = 0.0;
  double cusum_down = 0.0;
  double prior_sigma = 0.0;  ///< the prior scale (floored), self-starting only
  double prior_dof = 0.0;    ///< its degrees of freedom
  double last_z = 0.0;       ///< the detection statistic of the last cycle, N(0, 1) in control
  double previous_z = 0.0;
  /// The last cycle's deviation from the baseline in units of `sigma` (recursive residual): the
  /// pattern isolation compares with the signatures, which are in units of the model's spread.
  double last_deviation = 0.0;
  int quiet_cycles = 0;  ///< consecutive cycles with |z| < clear_z while alarmed
  ChangeState state = ChangeState::kLearning;
  std::string rule;         ///< the rule that raised the current state ("cusum", "jump", "pair")
  double rule_value = 0.0;  ///< its statistic
  double rule_threshold = 0.0;
};

/// Feeds one observation (NaN is ignored; `reported_sigma` may be NaN). Returns the new state.
/// With a prior (finite positive `prior.sigma`, the model's measured cycle-to-cycle spread)
/// detection starts at the second observation, on recursive residuals. Without
/// one, the spread is the sample standard deviation of the first baseline_cycles widened by one
/// standard error of itself (1 + 1/sqrt(2 (n - 1))); the estimator's reported sigma is used only
/// if that is zero. A stream keeps the mode of its first observation.
/// WARN and ALARM latch until the stream has been quiet for clear_cycles, then detection
/// restarts against the same baseline.
ChangeState update(const ChangeDetectorModel& model, ChangeDetectorData& data, double value,
                   double reported_sigma, PriorScale prior = {});

/// Standardised deviation of `value` from the baseline mean, in sigma (0 while learning).
[[nodiscard]] double z_score(const ChangeDetectorData& data, double value);

}  // namespace gravitas::diagnostics
