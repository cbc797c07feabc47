#pragma once

#include <CLI/CLI.hpp>

namespace gravitas::daemon::cli {

/// `gravitas rebaseline DEVICE [--joint N] [--reason TEXT]`: tells gravitasd over DDS that a
/// device (or one joint) was repaired or had a part swapped; prints the daemon's reply. Exit 0
/// when accepted, 1 when refused or no daemon answered. Link gravitas_rebaseline_command.
void add_rebaseline_command(CLI::App& app);

}  // namespace gravitas::daemon::cli
