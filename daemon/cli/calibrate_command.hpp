#pragma once
// `gravitas calibrate`: the one-shot calibration of a simulated device, with the
// paper's Table 1 over seeded trials and the parameter trace of its Figure 1.

#include <CLI/CLI.hpp>

namespace gravitas::daemon::cli {

void add_calibrate_command(CLI::App& app);

}  // namespace gravitas::daemon::cli
