#pragma once
// What every `gravitas` subcommand shares: the --db option and its resolution, read-only
// opening of the history, time options, and the top-level error handling.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "daemon/store/history_reader.hpp"

namespace gravitas::daemon::cli {

/// Registers `--db PATH` (default: $GRAVITAS_DB, $STATE_DIRECTORY/history.db, then
/// /var/lib/gravitas/history.db).
void add_database_option(CLI::App& command, std::string& target);
/// Opens the resolved database read-only; a StoreError explains a missing or bad file.
[[nodiscard]] store::HistoryReader open_history(const std::string& db_option);

/// Registers `--since T` / `--until T` (ISO 8601 or journalctl-style relative times).
void add_time_options(CLI::App& command, std::string& since, std::string& until);
/// Empty text means "no bound".
[[nodiscard]] std::optional<double> optional_time(const std::string& text, double now_unix_s);

/// Throws std::invalid_argument listing the known devices when `device_id` is set but unknown.
void require_known_device(const store::HistoryReader& store,
                          const std::optional<std::string>& device_id);
/// Empty text means "every device".
[[nodiscard]] std::optional<std::string> optional_text(const std::string& text);

/// Thrown by a subcommand, after its output, whose outcome is an exit status other than 0 (not
/// an error: `gravitas check` exits 3 when a full calibration is due).
struct ExitStatus {
  int code = 0;
};

/// Parses and runs the selected subcommand; prints errors as "gravitas: error: ..." and returns
/// the exit code (0 success, 1 runtime error, 2 usage error, or an ExitStatus).
[[nodiscard]] int run_cli(CLI::App& app, int argc, char** argv);

}  // namespace gravitas::daemon::cli
