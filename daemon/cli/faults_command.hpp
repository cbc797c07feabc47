#pragma once

#include <CLI/CLI.hpp>

namespace gravitas::daemon::cli {

/// `gravitas faults`: stored fault events.
void add_faults_command(CLI::App& app);

}  // namespace gravitas::daemon::cli
