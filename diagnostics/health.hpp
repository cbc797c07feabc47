#pragma once
// Health verdicts: what diagnostics concludes from the calibration history. Plain data, and the
// one domain type of health: the store's verdicts and events, the DDS health and diagnostics
// messages and the CLI's text are each a mapping of it at their edge. Levels are the ROS
// diagnostic_msgs levels (OK=0, WARN=1, ERROR=2, STALE=3); their names (to_string) are the one
// table of them, stored in the database and printed by the CLI.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "plant/fault.hpp"

namespace gravitas::diagnostics {

enum class Level : std::uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };

[[nodiscard]] std::string_view to_string(Level level);  ///< "OK", "WARN", "ERROR", "STALE"
[[nodiscard]] std::optional<Level> level_from_string(std::string_view name);
/// The level of a wire value (a DDS or ROS `level` byte); nullopt for a value past STALE.
[[nodiscard]] std::optional<Level> level_from_wire(std::uint8_t value);

/// What a joint's verdict rests on, so that consumers (the store's fault events, the journal)
/// decide by type and never by reading the message.
enum class Basis : std::uint8_t {
  kNominal,       ///< converged, nothing past a threshold (or the baseline still being learned)
  kUnobservable,  ///< gravity cannot self-test the joint: OK, the reason in the message
  kSelfTest,      ///< the calibration's self-test failed (its typed cause is in the result)
  kCycleLimit,    ///< the cycle's own figures: peak current, interval widths, finite estimates
  kDrift,         ///< a change detector: the joint's parameters moved from its baseline
  kDeviceError,   ///< the device could not be calibrated (model, validation, a cycle that threw)
  kStale,         ///< no fresh cycle within the limit
  /// The last calibration was interrupted (aborted, motion not permitted, the device taken
  /// over): no fresh evidence; the level is the verdict before it.
  kInterrupted,
};

/// One statistic that supports a verdict, and how far it is past its threshold.
struct Evidence {
  std::string statistic;  ///< e.g. "cusum_up(gain_deg_per_v)", "status", "jump(offset_deg)"
  double value = 0.0;
  double threshold = 0.0;
};

/// A candidate explanation of what is wrong with one joint.
struct FaultHypothesis {
  plant::FaultKind kind = plant::FaultKind::kSensorGain;  ///< named by plant::to_string
  int joint = 0;                                          ///< 1-based
  double confidence = 0.0;  ///< in [0, 1]; the hypotheses of one joint sum to at most 1
  std::vector<Evidence> evidence;
};

/// Extrapolation of the most drifting parameter of a joint.
struct Trend {
  std::string parameter;                  ///< feature name, e.g. "gain_deg_per_v"
  double slope_per_cycle = 0.0;           ///< in the parameter's unit
  double sigma_per_cycle = 0.0;           ///< slope in units of the baseline spread
  std::optional<double> cycles_to_limit;  ///< until the ERROR limit at this slope, if approaching
};

struct JointHealth {
  int joint = 0;  ///< 1-based; 0 for a device whose joints are not known (its model did not load)
  Level level = Level::kOk;
  Basis basis = Basis::kNominal;
  std::string message;                      ///< one line for humans
  std::vector<FaultHypothesis> hypotheses;  ///< ranked, most likely first
  std::vector<Evidence> evidence;           ///< every statistic past its threshold
  std::optional<Trend> trend;
  bool baseline_ready = false;  ///< false while the healthy baseline is still being learned
};

struct DeviceHealth {
  std::string device_id;
  Level level = Level::kOk;  ///< worst of the joints (or STALE)
  std::string message;
  std::int64_t cycle = 0;  ///< number of cycles assessed, this one included
  std::vector<JointHealth> joints;
};

/// The statistics of `evidence` as one line for people: "name = value (threshold t); ...".
[[nodiscard]] std::string describe(const std::vector<Evidence>& evidence);

/// The same verdict with every joint (and the device) STALE for `reason`: no fresh evidence.
/// Hypotheses and trends are kept: they are the last known.
[[nodiscard]] DeviceHealth mark_stale(DeviceHealth health, const std::string& reason);

/// The health of a device that cannot be calibrated (its model failed to load or validate, a
/// cycle threw): ERROR with `reason` on every joint of `last`, or, when `last` has no joints,
/// on joints 1..`joints` fresh; `joints` 0 (model not loaded) gives one record for the device
/// as a whole, joint 0.
[[nodiscard]] DeviceHealth device_error(DeviceHealth last, int joints, const std::string& reason);

/// The health after a calibration that was interrupted for `reason`: `last`'s levels (an
/// interruption is not a fault), each joint's message saying so before the last verdict's; with
/// no verdict before it, joints 1..`joints` WARN: the device has not been verified yet.
[[nodiscard]] DeviceHealth interrupted(DeviceHealth last, int joints, const std::string& reason);

/// The worst joint's level and a one-line count ("all joints healthy", "2 joint(s) WARN").
void summarise(DeviceHealth& health);

}  // namespace gravitas::diagnostics
