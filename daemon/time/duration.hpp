#pragma once
// Durations as people write them, one grammar for the daemon (config file, --interval) and the
// CLI (--since -1h30min, "2 days ago"): a sum of <number><unit> parts, optionally separated by
// spaces ("1h30m", "1h 30min", "1.5h", "2 days"). Every part needs a unit, because "10" alone
// could mean seconds, minutes or milliseconds; the only bare number is "0". Units (kUnits): us,
// ms, s, m, h, d, w, M (month, 30.44 d), y (365.25 d) and their spelled-out forms.

#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace gravitas::daemon::time {

/// One spelling of a unit and its length in microseconds.
struct Unit {
  std::string_view name;
  std::int64_t microseconds;
};

/// Every unit spelling, case as listed. Single letters are case-sensitive (m = minute,
/// M = month, as in systemd.time(7)); longer spellings also match in any case ("Days", "MIN").
[[nodiscard]] std::span<const Unit> units();

/// The largest span a caller accepts and how its messages spell it ("168h (7 days)").
struct SpanLimit {
  std::chrono::microseconds max;
  std::string_view spelled;
};

/// Parses a span of at most `limit.max`, surrounding spaces ignored. Throws std::invalid_argument
/// whose what() is only the reason ("a unit is missing after 90: add one, e.g. 90s"); callers
/// add the text and the accepted forms. Sums are checked against the limit part by part, so no
/// input overflows. A span finer than a microsecond is refused, not rounded.
[[nodiscard]] std::chrono::microseconds parse_span(std::string_view text, SpanLimit limit);

/// The longest duration parse_duration accepts: 7 days ("168h"). Every schedule, timeout, lease
/// and period derived from one (an interval times thresholds.stale_after_intervals <= 1000
/// included) then fits the 32-bit seconds of a DDS duration and every timer's arithmetic.
inline constexpr std::chrono::milliseconds kMaxDuration{7LL * 24 * 3600 * 1000};

/// The daemon's durations: a span (parse_span) of at most kMaxDuration in whole milliseconds.
/// Throws std::invalid_argument naming the text, the reason, the accepted forms and the maximum.
[[nodiscard]] std::chrono::milliseconds parse_duration(std::string_view text);

/// The shortest form parse_duration reads back ("0", "250ms", "30s", "1h30m").
[[nodiscard]] std::string format_duration(std::chrono::milliseconds duration);

}  // namespace gravitas::daemon::time
