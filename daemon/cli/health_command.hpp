#pragma once

#include <CLI/CLI.hpp>

namespace gravitas::daemon::cli {

/// `gravitas health [--domain N] [--follow] [--format table|json]`: the live health of every
/// device and joint, read from gravitasd's DDS health topic. Link gravitas_health_command.
void add_health_command(CLI::App& app);

}  // namespace gravitas::daemon::cli
