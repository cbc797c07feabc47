#pragma once
// Durations as people write them in config files and flags: "0", "500ms", "30s", "5m", "1h",
// and sums such as "1h30m".

#include <chrono>
#include <string>
#include <string_view>

namespace gravitas::daemon::service {

/// Parses a non-negative duration. Units: ms, s, m, h; a bare "0" needs none. Throws
/// std::invalid_argument naming the text and the accepted forms.
[[nodiscard]] std::chrono::milliseconds parse_duration(std::string_view text);

/// The shortest form parse_duration reads back ("0", "250ms", "30s", "1h30m").
[[nodiscard]] std::string format_duration(std::chrono::milliseconds duration);

}  // namespace gravitas::daemon::service
