#pragma once

#include <CLI/CLI.hpp>

namespace gravitas::daemon::cli {

/// `gravitas show CYCLE`: one stored cycle in full.
void add_show_command(CLI::App& app);

}  // namespace gravitas::daemon::cli
