#pragma once
// `gravitas health`: subscribe to the health topic and print the live health of every device
// and joint, once (the current state, which TRANSIENT_LOCAL delivers to a new reader at once) or
// following every change.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "daemon/dds/network_settings.hpp"
#include "diagnostics/health.hpp"
#include "idl/gravitas.h"

namespace gravitas::daemon::dds {

/// Row order of `gravitas health`.
enum class HealthSort {
  kDevice,  ///< by device id, then joint (the default)
  kLevel,   ///< worst level first (STALE, ERROR, WARN, OK), then device and joint
};

/// How the view prints: a table, csv (a header, then one row per joint), json (an array with one
/// joint object per line) or jsonl (one joint object per line). With follow, json prints like
/// jsonl: one object per change.
enum class HealthFormat : std::uint8_t { kTable, kCsv, kJson, kJsonl };

struct HealthViewOptions {
  int domain_id = 0;
  bool follow = false;
  HealthFormat format = HealthFormat::kTable;
  /// Only these devices (exact ids, or a prefix ending in '*'); empty: every device.
  std::vector<std::string> devices;
  /// Only joints at this level or above.
  diagnostics::Level min_level = diagnostics::Level::kOk;
  HealthSort sort = HealthSort::kDevice;
  /// Without --follow: how long to wait for the first sample before reporting no daemon.
  std::chrono::milliseconds discovery_timeout{5000};
  NetworkSettings network;
  /// Text of a wall-clock time (Unix seconds) on follow lines; default "@SECONDS" (the CLI
  /// passes ISO 8601 in the zone --utc/--local chose).
  std::function<std::string(double)> format_time;
};

/// Runs the view; returns the process exit code (0 ok, 1 no daemon answered, 2 bad options).
/// With follow, runs until `stop` becomes true; every line then starts with (table, csv) or
/// holds ("seen_at", json) the wall-clock time the change was seen. Without follow, the table
/// ends with the health_summary line; the machine formats hold only the joints.
int run_health_view(const HealthViewOptions& options, std::ostream& out, std::ostream& err,
                    const std::atomic<bool>& stop);

/// Parses a level name (OK, WARN, ERROR, STALE; any case). Throws std::invalid_argument.
[[nodiscard]] diagnostics::Level parse_level(const std::string& name);

/// Parses "table", "csv", "json" or "jsonl". Throws std::invalid_argument naming the accepted
/// values.
[[nodiscard]] HealthFormat parse_health_format(const std::string& name);

/// Whether `device_id` is one of `patterns` (exact, or prefix with a trailing '*'); every id
/// matches an empty list.
[[nodiscard]] bool device_matches(const std::string& device_id,
                                  const std::vector<std::string>& patterns);

/// `<d> device(s), <j> joint(s): <a> OK, <b> WARN, <c> ERROR, <e> STALE` over `health`.
[[nodiscard]] std::string health_summary(const std::vector<gravitas::msg::JointHealth>& health);

/// Text forms, also used by tests.
[[nodiscard]] std::string health_table(const std::vector<gravitas::msg::JointHealth>& health);
[[nodiscard]] std::string health_json(const gravitas::msg::JointHealth& joint);
[[nodiscard]] std::string health_csv_header();
[[nodiscard]] std::string health_csv_row(const gravitas::msg::JointHealth& joint);

}  // namespace gravitas::daemon::dds
