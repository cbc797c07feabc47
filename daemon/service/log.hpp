#pragma once
// Logging to stderr in the form journald parses: "<priority>message", one line per record
// (sd-daemon(3)). Safe to call from any thread.

#include <string_view>

namespace gravitas::daemon::service {

enum class Priority : int {
  kError = 3,
  kWarning = 4,
  kNotice = 5,
  kInfo = 6,
  kDebug = 7,
};

/// Writes "<N>message\n" with a single write(2), so lines of different threads never interleave.
void log(Priority priority, std::string_view message);

/// Records below this priority are dropped (default: kInfo).
void set_log_threshold(Priority lowest_kept);

}  // namespace gravitas::daemon::service
