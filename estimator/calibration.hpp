#pragma once
// The autonomous calibration procedure (paper sections 3-5, with the default method's refinements):
//   1. for each gravity-observable joint, the others locked: Coulomb and viscous friction under PD
//      control at two speeds, then the gain phase, the composite adaptive controller with the
//      gravity polynomial in the scaled sensor value on a soft-started triangle wave;
//   2. the offset phase: all those joints together, then the offsets of every joint at once.
// Method "paper": polynomial of degree 2, arccos post-processing, offsets from the adaptive law on
// the trigonometrically expanded two-link model. Method "default": degree 4 polynomial for the
// adaptive phase, then batch refinements (a direct cosine fit for each gain and a joint
// Gauss-Newton fit of the chain's gravity model for the offsets) with 95 % intervals.
//
// Shaped f(model, data, args): CalibrationModel is immutable, CalibrationData holds every buffer
// (allocated before a phase starts, so the 1 kHz loop never touches the heap).

#include <cstdint>
#include <optional>
#include <stop_token>
#include <string>
#include <string_view>
#include <vector>

#include "estimator/calibration_result.hpp"
#include "estimator/composite_adaptive.hpp"
#include "estimator/gravity_model.hpp"
#include "estimator/interval_prior.hpp"
#include "estimator/offset_fit.hpp"
#include "estimator/sensor_scaling.hpp"
#include "estimator/single_joint_fit.hpp"
#include "plant/device_description.hpp"
#include "plant/hardware_interface.hpp"

namespace gravitas::estimator {

enum class Method : std::uint8_t { kPaper, kDefault };

[[nodiscard]] std::string_view to_string(Method method);
[[nodiscard]] std::optional<Method> method_from_string(std::string_view name);

/// Control, in scaled sensor units (s = +/-1 at the joint limits).
struct ControlOptions {
  double stiffness_fraction = 1.0;  ///< K_D * Lambda = this * max joint torque, per unit s
  double sliding_bandwidth_rad_per_s = 10.0;  ///< Lambda (3 and 25 limit-cycled on two-link)
  CompositeAdaptiveModel law{};
  /// The gain phase uses c1 = min(law.tracking_weight, this * K_D of the joint). c1 weighs the
  /// sliding variable against the torque prediction error, so it has the unit of K_D (N m s per
  /// scaled unit) and must scale with the joint's torque: c1 = 0.01 is 0.085 and 0.17 K_D on
  /// two-link (unchanged by this bound) but 1.9 K_D on six-dof's wrist pitch and yaw, where the
  /// tracking term drove joint 6 into a bang-bang cycle at the current limits (seed 1: 5.6 % of
  /// its sensor samples saturated). On six-dof seeds 1-3: 0.1 and 0.2 all within bounds, 0.5
  /// saturated joint 6 on seed 2, 1.0 on seeds 1-3.
  double tracking_weight_per_damping = 0.2;
  double regressor_filter_omega_rad_per_s = 30.0;
  int regressor_filter_stages = 2;
  double coulomb_velocity_scale = 0.02;  ///< smooth sign: tanh(v / scale), units of s per second
  bool keep_tendons_taut = true;  ///< common-mode current so neither tendon drops below pretension
  double move_s = 1.0;            ///< return to mid-range before locking
};

/// The triangle wave of the friction and gain phases (paper section 4.1).
struct ExcitationOptions {
  double range_fraction = 0.85;  ///< triangle turning points at +/- this
  double corner_blend_s = 0.2;   ///< 0.04 excited the drive (alpha2 -0.32 %), 0.3 slowed settling
};

/// Friction identification under PD control at two speeds (paper section 4.2). The default
/// method runs none: its gain phase adapts the Coulomb level itself (a column tanh(s_dot_r / eps)
/// in the composite law) and the cosine refinement fits it, which saves 14 s per joint. Measured
/// over two-link seeds 1-20 with the default gain phase: with the friction phase (one period at
/// each speed, 58.7 s in all) worst gain error 0.040 %, offset 0.012 deg; without it (29.5 s)
/// 0.027 %, 0.016 deg. The paper method keeps one period at each speed (its offset phase feeds
/// Coulomb forward).
struct FrictionOptions {
  double slow_period_s = 8.0;
  double fast_period_s = 3.0;
  double soft_start_s = 1.5;
  /// Triangle periods at each friction speed after its soft start; 0: no friction phase.
  int periods = 0;
};

/// The gain phase of each joint: the composite adaptive law on a soft-started triangle wave. It
/// ends at the first whole period after min_phase_s at which the estimates have settled (the
/// online test below), and at phase_s at the latest (then it is repeated, see attempts).
struct GainOptions {
  /// Measured with the period below on two-link units 101-300: the worst gain error is that of
  /// a 1.5 s soft start with 4 s periods (0.035 / 0.025 % against 0.032 / 0.022 %) for 2.25 s
  /// less per joint, and no run needs a repeat (with 1.5 s and 4 s some did: 39.0 s of device
  /// time at most). The envelope's peak acceleration (4.5 / T scaled units per s^2 on this wave,
  /// 6.0 at 0.75 s) stays below that of the wave's corners.
  double soft_start_s = 0.75;
  /// 3 s biased joint 1's gain by -0.03 % (faster corners excite the drive); 3.5 s did not.
  double period_s = 3.5;
  /// Longest run: soft start plus four whole periods; a run that has not settled by then failed.
  double phase_s = 14.75;
  /// Shortest run: soft start plus two whole periods (the fit then holds two up and two down
  /// sweeps). Two-link units 101-300 settled at this boundary in every run.
  double min_phase_s = 7.75;
  /// The batch refinement skips the soft start and half a period: while the zero-start
  /// estimates settle (about 2 s with the forgetting rate below) the tracking transient excites
  /// drive dynamics the model lacks. Two-link seeds 1-20, 4 s periods, fitting the first 9.5 s:
  /// from 1.5 s worst gain error 0.045 %, from 3.5 s 0.028 %, from 5.5 s 0.024 %. Starting
  /// earlier than soft start plus half a period (2.0 instead of 2.5 s) made the settle band
  /// hold over a longer window: more runs went past the minimum (mean device time +6 s).
  double fit_from_s = 2.5;
  /// lambda0 of the composite law in the gain phase: 0.2/s settled joint 2 after 6 s, 1/s after
  /// 4-4.5 s, 2/s after about 3.5 s with the smallest offset errors of the three (seeds 1-20).
  double forgetting_rate_per_s = 2.0;
  /// Quintic move to rest at mid-range before the first gain run, as before a repeat: every
  /// measured run starts alike whether or not it is a repeat.
  bool start_from_rest = true;
  /// Settling test, every half period: the gravity function of the mean estimate over the last
  /// whole period against that of the whole period half a period earlier, at nine points of the
  /// excited range; settled when the largest change is below this fraction of its largest value
  /// in convergence_periods consecutive checks.
  double convergence_tolerance = 0.02;
  int convergence_periods = 1;
  // A gain phase whose estimates had not settled is run once more from zero estimates before
  // the joint is declared not converged: a faulty joint fails the repeat as well.
  int attempts = 2;
  // Gain phases run and discarded before the measured one (none: starting every run from rest
  // and fitting from fit_from_s made the first run read like a repeat).
  int warmup_runs = 0;
  double settle_band = 0.05;  ///< of the largest coefficient, for converged_after_s
  /// The phase does not end before every polynomial coefficient has stayed within this fraction
  /// of the largest one around the last period's mean for the whole fit window.
  double fit_settle_band = 0.2;
};

/// The paper's offset phase (method paper): both joints of the planar two-link chain together.
struct PaperOffsetOptions {
  double period_s = 8.0;  ///< joint j uses this * (1 + 0.29 j)
  double phase_s = 30.0;
  double soft_start_s = 3.0;    ///< soft start of both joints
  double corner_blend_s = 0.2;  ///< triangle corner blend
  // P(0) = this * I: 1e3 saturated 4 of seeds 1-10; 30, 100, 300 none of 1-30.
  double initial_gain = 1e2;
};

/// Antagonism test after each gain phase (2 s): this current is added to both motors of the
/// joint held at mid-range; a net torque above max_fraction of one tendon's pull means a tendon
/// that cannot pull. 0 switches the test off.
struct AntagonismOptions {
  double current_a = 0.5;
  double max_fraction = 0.4;
};

/// Backlash probe after the antagonism test (see reversal_probe in backlash_probe.cpp): at the
/// pose of least gravity load inside the swept range (keeping margin_scaled from its ends), a
/// sine of load_ratio times that load, clamped to [min, max] fraction of the joint's torque
/// limit, at frequency_hz, measured over `periods` periods. 0 for the ratio switches the probe
/// off. Measured on two-link (seeds 1-3, tendon_slack on each joint): at ratio 1.5 joint 2's load
/// never reversed (0.3 deg changed nothing); ratio 4 at 15 Hz raised the statistic from 0.028 /
/// 0.029 (spread about 2 %) to 0.049 / 0.068 at 0.15 deg and 0.060 / 0.089 at 0.3 deg (joint 1 /
/// joint 2); 10 Hz gave about half the rise.
struct BacklashOptions {
  double load_ratio = 4.0;
  double min_fraction = 0.05;
  double max_fraction = 0.6;
  double frequency_hz = 15.0;
  int periods = 15;  ///< 1 s of fit; the statistic's healthy spread is a few percent of its rise
  double margin_scaled = 0.1;
};

/// The second-pose sweep before the offset fit (pose_sweep.hpp, default method): the second
/// moving joint moves to +/- `distal_pose_scaled` and locks, the first sweeps once more (soft
/// start, `periods` triangle periods over the gain phase's range), and the offset fit estimates
/// the second joint's torque scale beside the offsets. 0 switches it off (and the scale with it).
/// Measured reasons and costs: docs/ESTIMATOR.md, "Offsets together".
struct PoseSweepOptions {
  double distal_pose_scaled = 0.8;
  /// The second joint's move to its pose runs during the first joint's soft start, both under
  /// PD (no sample of either is fitted), so the soft start lasts at least control.move_s.
  double soft_start_s = 1.0;
  double period_s = 3.5;  ///< the gain phase's: at 3 s the offsets moved by 0.02-0.04 deg
  int periods = 1;
};

/// Batch fits on the recorded samples: friction, the cosine refinement, the chain's offsets.
struct BatchFitOptions {
  bool refine = true;  ///< batch refinements and intervals (default method)
  BatchOptions fit{};
  double block_s = 2.0;  ///< covariance block length (a half period of the gain wave)
  /// Pool the intervals with the model's measured error scale where one was measured
  /// (estimator/interval_prior.hpp); false: the run's own interval.
  bool measured_interval_prior = true;
};

/// The self-test's verdict thresholds and the online checks of every run.
struct SelfTestOptions {
  double max_bad_sample_fraction = 0.01;  ///< invalid or saturated sensor samples
  double max_current_saturation_fraction = 0.02;
  // A dead channel still carries electrical noise and ADC quantisation, so "stuck" means the
  // reading stays inside a band a few noise widths wide, not that it repeats exactly: with exact
  // repeats the check never fired on the plant and a stuck sensor ended as `diverged`.
  double stuck_samples = 500;  ///< samples inside the band while commanded to move
  double stuck_band_v = 0.02;  ///< half width around the run's first reading (noise is 1.5 mV)
  double stuck_travel_scaled = 0.2;  ///< ... and the reference moved at least this far meanwhile
  double end_stop_scaled = 0.97;     ///< |scaled reading| beyond this: at an end stop, not stuck
  // A reading that stops changing after it had moved this far (scaled units) from the joint's
  // first one is a joint that stopped following, not a dead sensor. Two-link, a tendon broken
  // from the start, 40 units: joint 2 hung at -0.90 to -0.95 of its range in 6, inside the end-stop
  // band's reach of unit-to-unit sensor variation, and read as a stuck sensor before this.
  double stall_travel_scaled = 0.2;
  // Without a gravity model (the paper method's friction phase, the first second of a gain
  // phase from zero estimates) a healthy joint lags by about its gravity moment over kp (the
  // joint's maximum torque per scaled unit): measured in the friction phase over 600 two-link
  // and 12 six-dof units, the largest error sustained for 1 s was 0.56 median and 0.60 at most
  // on the heaviest joints (two-link joint 1, six-dof joint 2), and 0.62 at the heavy corner of
  // the tolerances (test HeavyCornerUnitPassesTheSelfTest, which today's procedure passes too);
  // a 0.6 limit failed 1 two-link unit in 600 at every cycle. A stalled or runaway joint
  // exceeds 1.
  double max_tracking_error = 0.8;  ///< scaled units, sustained for divergence_s
  double divergence_s = 1.0;
  double min_gravity_fraction = 0.02;   ///< gravity amplitude below this * max torque: unobservable
  double max_relative_gain_ci = 0.02;   ///< a wider 95 % interval is not converged
  double max_residual_fraction = 0.15;  ///< torque residual RMS over gravity amplitude
  /// |batch gain / adaptive gain - 1| above this: the two estimates of one gain disagree.
  double max_gain_disagreement = 0.05;
};

struct CalibrationOptions {
  Method method = Method::kDefault;
  int polynomial_degree = 4;  ///< of the adaptive gravity model, 2..kMaxPolynomialDegree
  double trace_rate_hz = 10.0;

  ControlOptions control{};
  ExcitationOptions excitation{};
  FrictionOptions friction{};
  GainOptions gain{};
  PaperOffsetOptions offset{};
  AntagonismOptions antagonism{};
  BacklashOptions backlash{};
  PoseSweepOptions pose_sweep{};
  BatchFitOptions batch{};
  SelfTestOptions self_test{};
};

/// The options of a method (paper: degree 2, no refinement; default: measured defaults).
[[nodiscard]] CalibrationOptions options_for(Method method);

/// In-plane angles of a planar two-link chain (method paper only), radians.
struct PlanarAngles {
  double rho[2] = {0.0, 0.0};  ///< placement rotation of each joint about z
  double com[2] = {0.0, 0.0};  ///< centre of mass direction in each joint's frame
  double gravity = 0.0;        ///< direction of gravity in the base plane
};

struct CalibrationModel {
  plant::DeviceDescription description;
  CalibrationOptions options;
  ChainModel chain;
  std::vector<SensorScaling> scaling;
  std::vector<double> max_torque_n_m;
  std::vector<std::string> unobservable_reason;  ///< empty for observable joints
  PlanarAngles planar;
  /// The model's measured error scale for the intervals (method default with
  /// BatchFitOptions::measured_interval_prior, a measured model); nullptr: the run's own.
  const MeasuredIntervalPrior* interval_prior = nullptr;
};

/// Throws std::invalid_argument saying which option is wrong for this device
/// (calibration_options.cpp).
void validate_options(const CalibrationOptions& options,
                      const plant::DeviceDescription& description);

/// Validates the options against the device. Throws std::invalid_argument with what is wrong.
[[nodiscard]] CalibrationModel make_calibration_model(const plant::DeviceDescription& description,
                                                      const CalibrationOptions& options);

/// Buffers of one run; reusable across runs of the same model.
struct CalibrationData {
  std::vector<RecordedSegment> sweeps;  ///< gain-phase recording per joint
  RecordedSegment pose_sweep;           ///< the second-pose sweep (pose_sweep.hpp)
  RecordedSegment motion;               ///< offset-phase recording
  RecordedSegment friction;             ///< scratch for the friction phase
  std::vector<std::vector<double>> trace_values;
  std::vector<double> trace_time;
};

/// Where a running calibration is, for a progress display.
struct CalibrationProgress {
  double time_s = 0.0;  ///< simulated seconds since calibrate() started
  /// 1-based joint of the phase; 0: every joint (the offset fits, done); in the offset phase the
  /// first joint while it makes its second-pose sweep.
  int joint = 0;
  /// "friction", "gain", "backlash", "antagonism" (per joint), "offset", then "done"; a static
  /// string.
  std::string_view phase;
  int step = 0;   ///< 0-based: the observable joints in calibration order, then the offset phase
  int steps = 0;  ///< observable joints + 1 (the offset phase); step == steps when done
  bool phase_changed = false;  ///< the first report of a phase (else a periodic one)
};

/// Told where calibrate() is: at every phase change and every period_s() simulated seconds in
/// between. Called on calibrate()'s thread between two samples (the device waits meanwhile), so
/// it should return quickly; it must not throw. It cannot change the result.
class CalibrationObserver {
 public:
  virtual ~CalibrationObserver() = default;
  virtual void on_progress(const CalibrationProgress& progress) = 0;
  /// Simulated seconds between periodic reports (> 0).
  [[nodiscard]] virtual double period_s() const { return 1.0; }
};

/// Runs the whole procedure on `hardware` (which must describe the same device). Never throws on
/// bad samples or faults: they end in a non-converged verdict with the reason.
///
/// `stop` is polled once per sample, before each command is written: once it is requested no
/// further command moves a joint, every joint is locked, and the result comes back with
/// `interrupted` set after at most a few more samples (no phase, probe or fit runs after it).
/// A default `std::stop_token` never stops.
///
/// `observer` (optional, not owned) hears the progress; without one nothing is reported, at the
/// cost of one pointer test per sample.
[[nodiscard]] CalibrationResult calibrate(const CalibrationModel& model, CalibrationData& data,
                                          plant::HardwareInterface& hardware,
                                          const std::stop_token& stop = {},
                                          CalibrationObserver* observer = nullptr);

/// Convenience: builds the model and data, then runs.
[[nodiscard]] CalibrationResult calibrate(plant::HardwareInterface& hardware,
                                          const CalibrationOptions& options,
                                          const std::stop_token& stop = {},
                                          CalibrationObserver* observer = nullptr);

}  // namespace gravitas::estimator
