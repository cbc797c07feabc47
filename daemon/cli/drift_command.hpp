#pragma once

#include <CLI/CLI.hpp>

namespace gravitas::daemon::cli {

/// `gravitas drift`: trend of each calibration parameter against its healthy baseline.
void add_drift_command(CLI::App& app);

}  // namespace gravitas::daemon::cli
