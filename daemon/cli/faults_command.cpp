#include "daemon/cli/faults_command.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

#include "daemon/cli/cli_common.hpp"
#include "daemon/cli/output_format.hpp"
#include "daemon/cli/record_json.hpp"
#include "daemon/cli/time_parse.hpp"
#include "daemon/program/program.hpp"
#include "daemon/report/text_table.hpp"

namespace gravitas::daemon::cli {

namespace {

struct FaultsOptions {
  std::string db;
  bool open = false;
  std::string device;
  int joint = -1;
  std::string kind;
  std::string since;
  std::string until;
  std::string format;
  bool follow = false;
};

std::atomic<bool> stop_requested{false};

// Only sets the flag; the follow loop polls it between short sleeps.
extern "C" void request_faults_stop(int /*signo*/) { stop_requested.store(true); }

// How often --follow reads the store again, and how long it sleeps between looks at the flag.
constexpr auto kFollowPoll = std::chrono::milliseconds(1000);
constexpr auto kStopCheck = std::chrono::milliseconds(100);

std::string optional_time_text(const std::optional<double>& unix_s) {
  return unix_s ? iso_time(*unix_s) : std::string();
}

std::string optional_id_text(const std::optional<std::int64_t>& id) {
  return id ? std::to_string(*id) : std::string();
}

const std::vector<std::string> kCsvHeader{
    "id",         "device_id",     "joint",          "kind",         "severity",
    "confidence", "open",          "opened_at",      "opened_cycle", "escalated_at",
    "cleared_at", "cleared_cycle", "cleared_reason", "evidence"};

std::vector<std::string> csv_fields(const store::FaultEvent& e) {
  return {std::to_string(e.id),
          csv_text(e.device_id),
          std::to_string(e.joint),
          csv_text(e.kind),
          std::string(store::severity_name(e.severity)),
          csv_number(e.confidence),
          e.is_open() ? "true" : "false",
          iso_time(e.opened_unix_s),
          optional_id_text(e.opened_cycle),
          optional_time_text(e.escalated_unix_s),
          optional_time_text(e.cleared_unix_s),
          optional_id_text(e.cleared_cycle),
          csv_text(e.cleared_reason),
          csv_text(e.evidence.dump())};
}

std::vector<std::string> table_fields(const store::FaultEvent& e) {
  return {std::to_string(e.id),
          e.device_id,
          e.joint == 0 ? std::string("device") : std::to_string(e.joint),
          e.kind,
          std::string(store::severity_name(e.severity)),
          report::format_fixed(e.confidence, 2),
          iso_time(e.opened_unix_s),
          e.escalated_unix_s ? iso_time(*e.escalated_unix_s) : "-",
          e.cleared_unix_s ? iso_time(*e.cleared_unix_s) +
                                 (e.cleared_reason.empty() ? "" : " (" + e.cleared_reason + ")")
                           : "open"};
}

// --follow: the matching events, then each new event and each change of a shown one (escalated,
// cleared), one line each, until SIGINT or SIGTERM. The store is read again every second.
void follow_faults(const store::HistoryReader& store, store::FaultFilter filter,
                   OutputFormat format, std::ostream& out) {
  std::signal(SIGINT, request_faults_stop);
  std::signal(SIGTERM, request_faults_stop);
  using Shown = std::pair<std::optional<double>, std::optional<double>>;  // escalated, cleared
  std::map<std::int64_t, Shown> shown;
  const bool open_only = filter.open_only;
  filter.open_only = false;  // a shown event's clearing is a change to print
  if (format == OutputFormat::kCsv) write_csv_row(out, kCsvHeader);
  while (!stop_requested.load()) {
    for (const auto& event : store.faults(filter)) {
      const Shown now{event.escalated_unix_s, event.cleared_unix_s};
      const auto known = shown.find(event.id);
      const bool changed = known != shown.end() && known->second != now;
      if (!changed && (known != shown.end() || (open_only && !event.is_open()))) continue;
      shown[event.id] = now;
      if (format == OutputFormat::kCsv) {
        write_csv_row(out, csv_fields(event));
      } else if (format == OutputFormat::kTable) {
        std::string line;
        for (const auto& field : table_fields(event)) line += (line.empty() ? "" : "  ") + field;
        out << line << '\n';
      } else {
        out << fault_to_json(event).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
            << '\n';
      }
    }
    out.flush();
    for (auto slept = std::chrono::milliseconds(0); slept < kFollowPoll && !stop_requested.load();
         slept += kStopCheck) {
      std::this_thread::sleep_for(kStopCheck);
    }
  }
}

void run_faults(const FaultsOptions& options, std::ostream& out) {
  const double now = now_unix_s();
  store::FaultFilter filter;
  filter.device_id = optional_text(options.device);
  if (options.joint >= 0) filter.joint = options.joint;
  filter.kind = optional_text(options.kind);
  filter.open_only = options.open;
  filter.since_unix_s = optional_time(options.since, now);
  filter.until_unix_s = optional_time(options.until, now);
  const auto format = parse_output_format(options.format);

  const auto store = open_history(options.db);
  require_known_device(store, filter.device_id);
  if (options.follow) {
    follow_faults(store, filter, format, out);
    return;
  }
  const auto events = store.faults(filter);
  switch (format) {
    case OutputFormat::kJson:
    case OutputFormat::kJsonl: {
      JsonRecordWriter writer(out, format);
      for (const auto& event : events) {
        writer.write(fault_to_json(event));
      }
      writer.finish();
      break;
    }
    case OutputFormat::kCsv:
      write_csv_row(out, kCsvHeader);
      for (const auto& e : events) {
        write_csv_row(out, csv_fields(e));
      }
      break;
    case OutputFormat::kTable: {
      using Align = report::TextTable::Align;
      report::TextTable table;
      table.add_column("id", Align::kRight);
      table.add_column("device_id", Align::kLeft);
      table.add_column("joint", Align::kRight);
      table.add_column("kind", Align::kLeft);
      table.add_column("severity", Align::kLeft);
      table.add_column("conf", Align::kRight);
      table.add_column("opened_at", Align::kLeft);
      table.add_column("escalated_at", Align::kLeft);
      table.add_column("cleared_at", Align::kLeft);
      for (const auto& e : events) {
        table.add_row(table_fields(e));
      }
      out << table.render();
      if (events.empty()) {
        std::cerr << (options.open ? "gravitas faults: no open fault events\n"
                                   : "gravitas faults: no fault events match\n");
      }
      break;
    }
  }
}

}  // namespace

void add_faults_command(CLI::App& app) {
  auto options = std::make_shared<FaultsOptions>();
  auto* command = app.add_subcommand("faults", "Fault events: opened, escalated, cleared");
  add_database_option(*command, options->db);
  command->add_flag("--open", options->open, "Only faults that are not cleared");
  command->add_option("--device", options->device, "Only this device id");
  command->add_option("--joint", options->joint, "Only this joint (0 = device-level)")
      ->check(program::at_least(0));
  command->add_option("--kind", options->kind, "Only this kind (e.g. sensor_gain)");
  add_time_options(*command, options->since, options->until);
  add_format_option(*command, options->format, {"table", "csv", "json", "jsonl"});
  add_time_zone_options(*command);
  command->add_flag("--follow,-f", options->follow,
                    "After the matching events, print each new event and each change of a shown "
                    "one (one line each; json prints one object per line), reading the store "
                    "every second, until Ctrl-C");
  command->callback([options] { run_faults(*options, std::cout); });
}

}  // namespace gravitas::daemon::cli
