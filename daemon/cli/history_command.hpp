#pragma once

#include <CLI/CLI.hpp>

namespace gravitas::daemon::cli {

/// `gravitas history`: per-joint calibration results over time.
void add_history_command(CLI::App& app);

}  // namespace gravitas::daemon::cli
