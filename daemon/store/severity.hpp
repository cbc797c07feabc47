#pragma once
// The level of a stored verdict or fault event: diagnostics' Level (the one health vocabulary),
// stored and printed by its upper-case name (diagnostics::to_string).

#include <string_view>

#include "diagnostics/health.hpp"

namespace gravitas::daemon::store {

using Severity = diagnostics::Level;

/// "OK", "WARN", "ERROR", "STALE" (diagnostics::to_string).
[[nodiscard]] std::string_view severity_name(Severity severity);
/// Inverse of severity_name; throws std::invalid_argument naming the accepted values.
[[nodiscard]] Severity parse_severity(std::string_view name);

}  // namespace gravitas::daemon::store
