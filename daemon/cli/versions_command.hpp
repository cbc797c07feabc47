#pragma once

#include <CLI/CLI.hpp>

namespace gravitas::daemon::cli {

/// `gravitas versions`: the calibration versions each device was given, and when each was in
/// effect (docs/STORE.md).
void add_versions_command(CLI::App& app);

}  // namespace gravitas::daemon::cli
