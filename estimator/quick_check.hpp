#pragma once
// The quick check between full calibrations: a few seconds of device time per joint that
// verifies the last calibration instead of repeating it. Each gravity-observable joint, the others
// locked, follows one soft-started triangle sweep under PD control with the last calibration's
// gravity compensation (gravity_compensation.hpp) and Coulomb friction fed forward. A linear fit
// of the recorded torque left over after that model, linearised around the last gain and offset,
// gives the changes of gain and offset since then, with the sweep's gravity amplitude, inertia
// and friction as nuisance parameters; the online self-tests of the calibration (stuck sensor,
// tracking divergence, sample and current saturation, hardware refusals) run as well. A change
// beyond its measured threshold, friction outside its band, a torque residual beyond its limit or
// a failed self-test fails the joint, and any failed joint means the device needs a full
// calibration.
//
// Shaped f(model, data, args) like calibrate(): QuickCheckData holds the buffers (reserved before
// a sweep starts, so the 1 kHz loop never touches the heap).

#include <cstdint>
#include <optional>
#include <stop_token>
#include <string>
#include <string_view>
#include <vector>

#include "estimator/calibration.hpp"
#include "estimator/calibration_result.hpp"
#include "estimator/failure_cause.hpp"
#include "estimator/interruption.hpp"
#include "estimator/measured_check_spread.hpp"
#include "estimator/offset_fit.hpp"
#include "plant/hardware_interface.hpp"

namespace gravitas::estimator {

/// Why a joint failed its check, as a type (string forms are the JSON contract).
enum class CheckCause : std::uint8_t {
  kNone,              ///< "none": passed (or not checked: unobservable)
  kNotCalibrated,     ///< "not_calibrated": the last calibration has no converged result
  kSelfTest,          ///< "self_test": an online self-test stopped the sweep (see self_test)
  kFitFailed,         ///< "fit_failed": the sweep's samples do not determine the changes
  kGainChanged,       ///< "gain_changed": |gain change| beyond its threshold
  kOffsetChanged,     ///< "offset_changed": |offset change| beyond its threshold
  kTorqueChanged,     ///< "torque_changed": the drive's gravity torque changed (motor, load)
  kFrictionChanged,   ///< "friction_changed": friction outside its band around the last one
  kResidualTooLarge,  ///< "residual_too_large": the last model does not explain the torque
};

[[nodiscard]] std::string_view to_string(CheckCause cause);
[[nodiscard]] std::optional<CheckCause> check_cause_from_string(std::string_view name);

/// The check's excitation and thresholds. The thresholds apply to the drift of each figure from
/// the reference sweep's (see check()); they are measured (docs/ESTIMATOR.md, "The quick check",
/// gives the figures and the command).
struct QuickCheckOptions {
  double soft_start_s = 1.0;  ///< quintic ramp into the triangle
  double period_s = 3.0;      ///< one up-and-down sweep over +/- the calibration's range fraction
  int periods = 1;
  /// Its fit keeps the samples faster than this fraction of the sweep speed (the 90th
  /// percentile of |ds/dt|). Half, not the calibration's 0.8: one short sweep, and its fit is
  /// linearised around the calibration's own model error. At 0.8 its RMS drift over healthy
  /// two-link units 1-60 was 5.9 times wider in joint 1's gain (0.00128 against 0.00022) and
  /// 3.6 times in its offset (0.026 against 0.0072 deg).
  double min_speed_fraction = 0.5;
  /// |relative gain change| above this (or above interval_factor times the last calibration's
  /// relative 95 % half-width of the gain, where that is wider) fails the joint.
  double max_gain_drift = 0.002;
  /// |offset change| above this (or interval_factor times the last offset's 95 % half-width,
  /// where that is wider) fails the joint, degrees.
  double max_offset_drift_deg = 0.1;
  double interval_factor = 1.0;
  /// The check's own measured spread per joint (index joint - 1; empty: not known): a joint's
  /// gain and offset thresholds are at least spread_factor times its RMS drift over healthy
  /// units (measured_check_spread.hpp), where that is wider than the floors above.
  std::vector<CheckSpread> joint_spread;
  double spread_factor = 5.0;
  double max_gravity_drift = 0.01;   ///< |relative change of the gravity torque|
  double max_friction_drift = 0.03;  ///< |relative change of the friction at sweep speed|
  double max_residual_growth = 1.5;  ///< torque residual RMS over the reference's
};

/// Validates the options (throws std::invalid_argument saying which is wrong).
void validate(const QuickCheckOptions& options);

/// The default options with `description`'s measured spread (measured_check_spread.hpp) when
/// its model was measured; the fixed floors alone otherwise.
[[nodiscard]] QuickCheckOptions quick_check_options_for(
    const plant::DeviceDescription& description);

struct JointCheck {
  int joint = 0;         ///< 1-based
  bool checked = false;  ///< false: unobservable, never moved
  bool passed = true;
  CheckCause cause = CheckCause::kNone;
  FailureCause self_test = FailureCause::kNone;  ///< when cause == kSelfTest
  std::string reason;                            ///< for people; empty when passed

  // What the sweep's fit found against the last calibration's model. These carry the check's own
  // model error (a few tenths of a degree and percent, the same on every sweep of one trajectory
  // on one unit), so verdicts use their drift from the reference sweep's figures.
  double gain_change = kNotAvailable;        ///< fitted gain / last gain - 1
  double offset_change_deg = kNotAvailable;  ///< fitted offset - last offset
  double gravity_change = kNotAvailable;     ///< fitted gravity torque / last one - 1
  double friction_n_m = kNotAvailable;       ///< friction at the sweep speed (Coulomb + viscous)
  double residual_fraction = kNotAvailable;  ///< fit residual RMS / the last gravity moment
  double sim_time_s = 0.0;                   ///< device time this joint took

  bool referenced = false;            ///< drifts below were measured against a reference sweep
  double gain_drift = kNotAvailable;  ///< gain_change - the reference's
  double offset_drift_deg = kNotAvailable;      ///< offset_change_deg - the reference's
  double gravity_drift = kNotAvailable;         ///< gravity_change - the reference's
  double friction_drift = kNotAvailable;        ///< friction / the reference's - 1
  double residual_growth = kNotAvailable;       ///< residual_fraction / the reference's
  double max_gain_drift = kNotAvailable;        ///< this joint's threshold of |gain_drift|
  double max_offset_drift_deg = kNotAvailable;  ///< this joint's threshold of |offset_drift_deg|
};

struct CheckResult {
  std::string device;
  std::uint64_t seed = 0;
  /// "ok": every checked joint passed; "failed": some did (or there was nothing to check
  /// against); "interrupted": a stop ended the check (it then decides nothing).
  std::string status;
  bool interrupted = false;
  Interruption interruption = Interruption::kNone;  ///< why, when interrupted
  bool needs_calibration = false;  ///< a full calibration is due (false when interrupted)
  bool reference = false;          ///< run without a reference: this is one (see check())
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;  ///< filled by the caller that owns a clock
  std::vector<JointCheck> joints;
  QuickCheckOptions options;  ///< the thresholds the drifts were compared with
};

/// Buffers of one check; reusable across checks of the same model.
struct QuickCheckData {
  std::vector<RecordedSegment> sweeps;  ///< per joint (empty for joints not swept)
};

/// Checks the device against `last` (the last calibration of this device, whose model
/// make_calibration_model gave `model`) and `reference`: the result of a check run without a
/// reference right after that calibration, on the healthy device (the reference sweep). Without
/// a reference the result is one: the self-tests and the calibration's residual limit decide it.
/// Each joint rests at mid-range, locked, before and after its sweep, so every sweep of a joint
/// starts alike. A `last` that is not converged on every observable joint, or lacks a gravity
/// model, moves nothing and returns needs_calibration with cause not_calibrated. Never throws on
/// bad samples or faults. `stop` is honoured as by calibrate(): polled once per sample before
/// each command; once requested every joint is locked and the result comes back `interrupted`.
[[nodiscard]] CheckResult check(const CalibrationModel& model, const QuickCheckOptions& options,
                                QuickCheckData& data, plant::HardwareInterface& hardware,
                                const CalibrationResult& last, const CheckResult* reference,
                                const std::stop_token& stop = {});

}  // namespace gravitas::estimator
