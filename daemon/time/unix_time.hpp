#pragma once
// Wall time as the daemon keeps it (ns since the Unix epoch, std::int64_t) and as the history
// stores it (seconds since the epoch, a REAL column). One pair of conversions: the store finds a
// cycle by its start time, so every writer must turn nanoseconds into seconds the same way.

#include <cmath>
#include <cstdint>

namespace gravitas::daemon::time {

[[nodiscard]] constexpr double unix_seconds(std::int64_t unix_ns) {
  return static_cast<double>(unix_ns) * 1e-9;
}

/// The nearest nanosecond (a REAL of today's times keeps about a microsecond).
[[nodiscard]] inline std::int64_t unix_ns(double unix_seconds) {
  return std::llround(unix_seconds * 1e9);
}

}  // namespace gravitas::daemon::time
