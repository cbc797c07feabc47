#pragma once
// `gravitas check`: the quick check on a simulated device. Calibrates the unit, takes the
// reference sweep, optionally injects a fault, checks, and exits 3 when a full calibration is
// due (0 when the calibration holds).

#include <CLI/CLI.hpp>

namespace gravitas::daemon::cli {

/// Exit status of `gravitas check` when the check says a full calibration is due.
inline constexpr int kCalibrationDueExitCode = 3;

void add_check_command(CLI::App& app);

}  // namespace gravitas::daemon::cli
