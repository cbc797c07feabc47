#pragma once
// Health levels of a verdict or fault event, as in ROS diagnostic_msgs/DiagnosticStatus. Their
// upper-case names are stored in the database and printed by the CLI.

#include <cstdint>
#include <string_view>

namespace gravitas::daemon::store {

enum class Severity : std::uint8_t {
  kOk,     ///< "OK"
  kWarn,   ///< "WARN"
  kError,  ///< "ERROR"
  kStale,  ///< "STALE": no fresh evidence (e.g. no cycle for too long)
};

[[nodiscard]] std::string_view severity_name(Severity severity);
/// Inverse of severity_name; throws std::invalid_argument naming the accepted values.
[[nodiscard]] Severity parse_severity(std::string_view name);

}  // namespace gravitas::daemon::store
