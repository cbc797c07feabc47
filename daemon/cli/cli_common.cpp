#include "daemon/cli/cli_common.hpp"

#include <iostream>
#include <stdexcept>
#include <string>

#include "daemon/cli/time_parse.hpp"
#include "daemon/program/program.hpp"
#include "daemon/store/database_path.hpp"

namespace gravitas::daemon::cli {

void add_database_option(CLI::App& command, std::string& target) {
  command.add_option("--db", target,
                     "History database (default: $GRAVITAS_DB, else $STATE_DIRECTORY/history.db, "
                     "else /var/lib/gravitas/history.db)");
}

store::HistoryReader open_history(const std::string& db_option) {
  return store::HistoryReader::open_reader(store::resolve_database_path(optional_text(db_option)));
}

void add_time_options(CLI::App& command, std::string& since, std::string& until) {
  command.add_option("--since", since,
                     "Only from this time: ISO 8601 (2026-05-01, 2026-05-01T12:00:00Z) or "
                     "relative (now, today, yesterday, -1h, \"2 days ago\")");
  command.add_option("--until", until, "Only up to this time (same forms as --since)");
}

std::optional<double> optional_time(const std::string& text, double now_unix_s) {
  if (text.empty()) {
    return std::nullopt;
  }
  return parse_time(text, now_unix_s);
}

std::optional<std::string> optional_text(const std::string& text) {
  if (text.empty()) {
    return std::nullopt;
  }
  return text;
}

void require_known_device(const store::HistoryReader& store,
                          const std::optional<std::string>& device_id) {
  if (!device_id) {
    return;
  }
  const auto devices = store.devices();
  std::string known;
  for (const auto& device : devices) {
    if (device.device_id == *device_id) {
      return;
    }
    known += (known.empty() ? "" : ", ") + device.device_id;
  }
  throw std::invalid_argument(
      "no device '" + *device_id + "' in " + store.path().string() +
      (known.empty() ? " (it holds no devices yet)" : " (known devices: " + known + ")"));
}

int run_cli(CLI::App& app, int argc, char** argv) {
  // Large outputs (a year of history as JSON) are written through iostreams only.
  std::ios::sync_with_stdio(false);
  if (const auto rejected = program::reject_unknown_subcommand(app, "gravitas", argc, argv)) {
    return *rejected;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return program::exit_for(app, error);
  } catch (const ExitStatus& status) {
    std::cout.flush();
    return status.code;
  } catch (const std::exception& error) {
    std::cout.flush();
    std::cerr << "gravitas: error: " << error.what() << '\n';
    return 1;
  }
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "gravitas: error: cannot write the output (disk full or closed pipe?)\n";
    return 1;
  }
  return 0;
}

}  // namespace gravitas::daemon::cli
