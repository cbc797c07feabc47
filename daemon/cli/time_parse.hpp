#pragma once
// Times on the command line, as journalctl and systemd.time(7) read them:
//   absolute  ISO 8601: 2024-05-01, 2024-05-01T12:00, 2024-05-01 12:00:00.250, with an optional
//             zone (Z, +02:00, +0200, +02, " UTC"); no zone means local time. HH:MM[:SS] alone
//             is today at that local time. @1714564800 is Unix seconds.
//   keywords  now, today, yesterday, tomorrow (midnights in local time)
//   relative  -1h, +30min, "2 days ago", "1h 30min ago", "3 weeks left": a sign or "ago"/"left"
//             around a span of daemon/time/duration.hpp (the daemon's grammar: every number
//             needs a unit, e.g. -90s; units us, ms, s, sec, second(s), m, min, minute(s), h, hr,
//             hour(s), d, day(s), w, week(s), M, month(s) (30.44 d), y, year(s) (365.25 d)).

#include <string_view>

#include "daemon/time/unix_time.hpp"

namespace gravitas::daemon::cli {

/// Seconds since the Unix epoch for `text`; relative forms count from `now_unix_s`. Throws
/// std::invalid_argument with the accepted forms when `text` is none of them, and when the time
/// is not finite (@nan, @inf) or lies outside the years 1 to 9999.
[[nodiscard]] double parse_time(std::string_view text, double now_unix_s);

using time::now_unix_s;

}  // namespace gravitas::daemon::cli
