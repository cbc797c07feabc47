#pragma once
// Wall time as the daemon keeps it (ns since the Unix epoch, std::int64_t) and as the history
// stores it (seconds since the epoch, a REAL column): one pair of conversions, because the store
// finds a cycle by its start time and every writer must turn nanoseconds into seconds the same
// way, and the one reading of the wall clock in each unit.

#include <chrono>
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

/// Wall-clock time now, ns since the epoch.
[[nodiscard]] inline std::int64_t now_unix_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// Wall-clock time now, seconds since the epoch.
[[nodiscard]] inline double now_unix_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace gravitas::daemon::time
