#pragma once
// The diagnostics monitor: calibration results in, health verdicts out. Pure: no I/O, no clock
// (the caller passes ages), state held in DiagnosticsData (Pinocchio's model/data split).
//
// Per cycle and joint, the one verdict policy: the convergence monitor turns a failed self-test
// (not_converged, diverged, saturated) into an immediate ERROR; an unobservable joint is OK with
// its reason (gravity cannot test it, which is no fault of the device); the drift monitor feeds
// every watched feature of every converged joint to its change detector; isolation compares the
// standardised deviations of all joints with the fault signatures and ranks (kind, joint)
// hypotheses; a converged joint past one of the cycle limits is WARN (or ERROR without finite
// estimates) unless drift already says as much or worse.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "diagnostics/change_detector.hpp"
#include "diagnostics/cycle_limits.hpp"
#include "diagnostics/features.hpp"
#include "diagnostics/health.hpp"
#include "diagnostics/signatures.hpp"
#include "estimator/calibration_result.hpp"

namespace gravitas::diagnostics {

struct DiagnosticsModel {
  ChangeDetectorModel detector;
  /// Which features the drift monitor watches (all but convergence time by default: its
  /// distribution is too irregular for a Gaussian detector).
  std::array<bool, kFeatureCount> watched{true, true, true, true, true, true, true, false, true};
  std::vector<Signature> signatures;
  /// prior[j][f]: the model's measured cycle-to-cycle spread of joint j's feature f and its
  /// unit-to-unit degrees of freedom, the detectors' prior scale (empty, or no finite positive
  /// sigma for a feature: learned from the first cycles instead).
  std::vector<std::array<PriorScale, kFeatureCount>> prior;
  /// Per joint, the friction feature's speed (MeasuredModel::friction_speed_rad_per_s).
  std::vector<double> friction_speed_rad_per_s;
  double isolation_sharpness = 8.0;  ///< softmax temperature on signature similarity
  int trend_window = 10;             ///< cycles of the slope fit
  double stale_after_s = 0.0;        ///< a device silent for longer is STALE (0: never)
  CycleLimits limits;                ///< on each converged cycle's own figures
};

/// A model for one device: default thresholds and that device model's measured spreads and
/// signatures (diagnostics/measured_models.hpp), or reasoned signatures and learned spreads for a
/// model nobody measured.
[[nodiscard]] DiagnosticsModel make_diagnostics_model(const std::string& device_model,
                                                      int joint_count);

struct JointMonitorData {
  std::array<ChangeDetectorData, kFeatureCount> streams{};
  std::vector<std::array<double, kFeatureCount>> recent;  ///< last trend_window values
  int failed_cycles = 0;                                  ///< consecutive self-test failures
};

struct DiagnosticsData {
  std::vector<JointMonitorData> joints;
  std::int64_t cycles = 0;
};

/// Assesses one calibration cycle. `data` must come from earlier calls on the same device (or
/// be empty). Never throws on odd results: a NaN field is skipped, a failed joint is an ERROR.
[[nodiscard]] DeviceHealth assess(const DiagnosticsModel& model, DiagnosticsData& data,
                                  const std::string& device_id,
                                  const estimator::CalibrationResult& result);

/// Starts a new baseline for joint `joint` (1-based) or, for 0, every joint: after a repair or a
/// part swap the old baseline describes another unit. The next converged cycle is the new
/// baseline's first. Joints beyond the data's are ignored.
void rebaseline(DiagnosticsData& data, int joint);

/// The verdict to publish when the last assessment is `age_s` old: STALE past the limit.
[[nodiscard]] DeviceHealth with_age(const DiagnosticsModel& model, DeviceHealth health,
                                    double age_s);

}  // namespace gravitas::diagnostics
