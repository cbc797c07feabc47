#pragma once
// Health verdicts: what diagnostics concludes from the calibration history. Plain data.
// Levels are the ROS diagnostic_msgs levels (OK=0, WARN=1, ERROR=2, STALE=3).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gravitas::diagnostics {

enum class Level : std::uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };

[[nodiscard]] std::string_view to_string(Level level);  ///< "OK", "WARN", "ERROR", "STALE"
[[nodiscard]] std::optional<Level> level_from_string(std::string_view name);

/// One statistic that supports a verdict, and how far it is past its threshold.
struct Evidence {
  std::string statistic;  ///< e.g. "cusum_up(gain_deg_per_v)", "status", "jump(offset_deg)"
  double value = 0.0;
  double threshold = 0.0;
};

/// A candidate explanation of what is wrong with one joint.
struct FaultHypothesis {
  std::string kind;         ///< the plant's fault names: "sensor_gain", "tendon_slack", ...
  int joint = 0;            ///< 1-based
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
  int joint = 0;  ///< 1-based
  Level level = Level::kOk;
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

}  // namespace gravitas::diagnostics
