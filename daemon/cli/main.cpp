// gravitas: the command-line interface. One subcommand per file; add yours to the list.
#include <CLI/CLI.hpp>

#include "daemon/cli/calibrate_command.hpp"
#include "daemon/cli/check_command.hpp"
#include "daemon/cli/cli_common.hpp"
#include "daemon/cli/daemon_command.hpp"
#include "daemon/cli/drift_command.hpp"
#include "daemon/cli/faults_command.hpp"
#include "daemon/cli/health_command.hpp"
#include "daemon/cli/history_command.hpp"
#include "daemon/cli/plot_command.hpp"
#include "daemon/cli/rebaseline_command.hpp"
#include "daemon/cli/show_command.hpp"
#include "daemon/cli/versions_command.hpp"
#include "daemon/program/program.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "gravitas: self-calibration and health of a tendon-driven hand-controller. Every command "
      "takes --help."};
  app.require_subcommand(1);
  gravitas::daemon::program::add_version_flag(app, "gravitas");
  gravitas::daemon::cli::add_calibrate_command(app);
  gravitas::daemon::cli::add_check_command(app);
  gravitas::daemon::cli::add_history_command(app);
  gravitas::daemon::cli::add_show_command(app);
  gravitas::daemon::cli::add_drift_command(app);
  gravitas::daemon::cli::add_faults_command(app);
  gravitas::daemon::cli::add_versions_command(app);
  gravitas::daemon::cli::add_plot_command(app);
  gravitas::daemon::cli::add_health_command(app);
  gravitas::daemon::cli::add_rebaseline_command(app);
  gravitas::daemon::cli::add_daemon_command(app);
  return gravitas::daemon::cli::run_cli(app, argc, argv);
}
