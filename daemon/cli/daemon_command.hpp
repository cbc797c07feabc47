#pragma once

#include <CLI/CLI.hpp>

namespace gravitas::daemon::cli {

/// Exit status of `gravitas daemon VERB` when gravitasd answered and refused the command (its
/// reason is printed on stderr).
inline constexpr int kExitRefused = 4;
/// Exit status of `gravitas daemon VERB` when no gravitasd answered within --timeout.
inline constexpr int kExitNoDaemon = 5;

/// `gravitas daemon calibrate|check|rebaseline|inject|clear|state ...`: drives a running
/// gravitasd over its DDS command topic and prints its reply. Exit 0 when accepted,
/// kExitRefused when refused, kExitNoDaemon when nothing answered, 1 on other errors.
/// Link gravitas_daemon_command.
void add_daemon_command(CLI::App& app);

}  // namespace gravitas::daemon::cli
