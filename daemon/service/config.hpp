#pragma once
// gravitasd's configuration: TOML with an embedded default (embedded_config(), which documents
// every key), overridden by command-line flags.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/dds/network_settings.hpp"
#include "daemon/pace/pace_settings.hpp"
#include "daemon/service/maintenance_window.hpp"
#include "diagnostics/cycle_limits.hpp"
#include "estimator/calibration.hpp"

namespace gravitas::daemon::service {

struct DeviceConfig {
  std::string id;  ///< unique per daemon: DDS key and store id
  /// Embedded model name ("two-link", "six-dof") or a device TOML file: the simulated device,
  /// and the model whose signatures diagnostics use. With a driver, only the latter.
  std::string model;
  std::uint64_t seed = 1;
  estimator::Method method = estimator::Method::kDefault;  ///< parsed from "default" or "paper"
  /// Path of a driver plugin (gravitas/driver.h); empty: the built-in simulator of `model`.
  std::string driver;
  std::string driver_config;  ///< handed to the driver's open(), as written
  /// Device file giving the description when the driver does not describe the device.
  std::string description;
  /// [[device]] pace: overrides the daemon's (daemon.pace, --pace); nullopt: the daemon's.
  std::optional<pace::PaceMode> pace;
};

/// What runs the devices' cycles (daemon.runner, --runner; see embedded_config()).
enum class RunnerKind : std::uint8_t {
  kEstimator,  ///< "estimator": the estimator calibrates the simulated device
  kSynthetic,  ///< "synthetic": a deterministic, seeded result after synthetic.cycle_time
};

/// "estimator" or "synthetic", as daemon.runner spells it.
[[nodiscard]] std::string_view to_string(RunnerKind runner);

/// Reads daemon.runner's spelling. Throws std::invalid_argument "<source>: daemon.runner: must
/// be "estimator" or "synthetic", not "<text>"".
[[nodiscard]] RunnerKind parse_runner(std::string_view text, std::string_view source);

struct Thresholds {
  /// [thresholds] max_current_fraction_warn, gain_ci95_halfwidth_warn_percent and
  /// offset_ci95_halfwidth_warn_deg: the cycle limits diagnostics applies (their defaults).
  diagnostics::CycleLimits cycle;
  int stale_after_intervals = 3;  ///< STALE when no cycle completed for this many intervals
};

/// How long the history keeps what, and how often the daemon enforces it (store/retention.hpp).
struct RetentionConfig {
  std::chrono::milliseconds interval{3600000};  ///< between background passes; 0: no retention
  double trace_max_age_days = 90.0;             ///< 0 keeps every trace
  double verdict_max_age_days = 0.0;            ///< 0 keeps every verdict
  double cycle_max_age_days = 0.0;              ///< 0 keeps every cycle (results and trace)

  bool operator==(const RetentionConfig&) const = default;
};

struct DaemonConfig {
  RunnerKind runner = RunnerKind::kEstimator;
  bool test_mode = false;
  std::uint64_t cycles = 0;                   ///< per device; 0: run until stopped
  unsigned workers = 0;                       ///< cycles at once; 0: one per core
  std::chrono::milliseconds interval{10000};  ///< between full calibrations (calibration_interval)
  std::chrono::milliseconds check_interval{0};  ///< between quick checks; 0: none
  /// Scheduled full calibrations only inside this daily window (local time); none: any time.
  /// A calibrate command runs at once all the same.
  std::optional<MaintenanceWindow> window;
  double jitter = 0.1;  ///< next start moved by up to this fraction of the interval
  std::chrono::milliseconds cycle_timeout{600000};  ///< a longer cycle is abandoned; 0: none
  std::vector<DeviceConfig> devices;
  Thresholds thresholds;
  std::string storage_path;  ///< empty: the store's default (store/database_path.hpp)
  RetentionConfig retention;
  int domain_id = 0;
  bool domain_given = false;  ///< dds.domain or --domain set it (else $ROS_DOMAIN_ID applies)
  dds::NetworkSettings network;
  std::chrono::milliseconds liveliness_lease{3000};
  std::chrono::milliseconds diagnostics_period{1000};  ///< rt/diagnostics republished; 0: never
  std::string command_token;
  std::chrono::milliseconds synthetic_cycle_time{200};
  /// daemon.pace (--pace), pace_priority, pace_max_miss_fraction: the devices' default pacing.
  pace::PaceSettings pace;
  std::string source;  ///< where it came from, for messages
};

/// The pacing of `device`'s cycles: the daemon's settings with the device's own mode, if any.
[[nodiscard]] pace::PaceSettings pace_for(const DaemonConfig& config, const DeviceConfig& device);

/// Reads a pace mode's spelling. Throws std::invalid_argument "<source>: <key>: must be "none"
/// or "realtime", not "<text>"".
[[nodiscard]] pace::PaceMode parse_pace(std::string_view text, std::string_view source,
                                        std::string_view key);

/// The embedded default configuration (TOML, with a comment on every key).
[[nodiscard]] std::string_view embedded_config();

/// Parses TOML text (call validate() once flags are applied); `source` names it in messages.
/// Throws std::invalid_argument naming the
/// source, the key and what is wrong (unknown keys are errors, so typos do not pass silently).
[[nodiscard]] DaemonConfig parse_config(std::string_view toml_text, std::string_view source);

/// Reads and parses a file (throws std::invalid_argument when it cannot be read); `hint` says
/// what to do then.
[[nodiscard]] DaemonConfig load_config_file(
    const std::string& path, const std::string& hint =
                                 "check the path and permissions, or omit --config to use the "
                                 "embedded default");

/// Where gravitasd looks for its configuration when given no --config: the build's
/// <sysconfdir>/gravitas/gravitasd.toml (/etc/gravitas/gravitasd.toml for the Debian package).
[[nodiscard]] std::string default_config_path();

/// The configuration file to read: `config_flag` when not empty (--config wins), else
/// `default_path` when anything is there (also one that cannot be read or examined, so that
/// reading it fails saying why), else empty: the embedded default.
[[nodiscard]] std::string config_file_to_read(const std::string& config_flag,
                                              const std::filesystem::path& default_path);

/// Parses a --device flag: "MODEL", "ID=MODEL" or "ID=MODEL:SEED". Throws std::invalid_argument.
[[nodiscard]] DeviceConfig parse_device_flag(std::string_view text, std::size_t index);

/// The configuration as TOML that parse_config reads back to the same values (every key, the
/// [commands] token included; not `source`).
[[nodiscard]] std::string to_toml(const DaemonConfig& config);

/// Checks cross-field rules (unique ids, a device at all, ...). Throws std::invalid_argument.
void validate(const DaemonConfig& config);

}  // namespace gravitas::daemon::service
