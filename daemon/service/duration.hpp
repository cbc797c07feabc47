#pragma once
// Durations as people write them in config files and flags: "0", "500ms", "30s", "5m", "1h",
// and sums such as "1h30m".

#include <chrono>
#include <string>
#include <string_view>

namespace gravitas::daemon::service {

/// The longest duration parse_duration accepts: 7 days ("168h"). Every schedule, timeout, lease
/// and period derived from one (an interval times thresholds.stale_after_intervals <= 1000
/// included) then fits the 32-bit seconds of a DDS duration and every timer's arithmetic.
inline constexpr std::chrono::milliseconds kMaxDuration{7LL * 24 * 3600 * 1000};

/// Parses a non-negative duration of at most kMaxDuration. Units: ms, s, m, h; a bare "0" needs
/// none. Throws std::invalid_argument naming the text, the accepted forms and the maximum.
[[nodiscard]] std::chrono::milliseconds parse_duration(std::string_view text);

/// The shortest form parse_duration reads back ("0", "250ms", "30s", "1h30m").
[[nodiscard]] std::string format_duration(std::chrono::milliseconds duration);

}  // namespace gravitas::daemon::service
