#pragma once

#include <CLI/CLI.hpp>

namespace gravitas::daemon::cli {

/// `gravitas plot drift|convergence ... --out FILE.svg|.png`: pictures of the history.
void add_plot_command(CLI::App& app);

}  // namespace gravitas::daemon::cli
