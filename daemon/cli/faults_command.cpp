#include "daemon/cli/faults_command.hpp"

#include <iostream>
#include <memory>

#include "daemon/cli/cli_common.hpp"
#include "daemon/cli/output_format.hpp"
#include "daemon/cli/record_json.hpp"
#include "daemon/cli/time_parse.hpp"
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
};

std::string optional_time_text(const std::optional<double>& unix_s) {
  return unix_s ? iso_utc(*unix_s) : std::string();
}

std::string optional_id_text(const std::optional<std::int64_t>& id) {
  return id ? std::to_string(*id) : std::string();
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
      write_csv_row(out, {"id", "device_id", "joint", "kind", "severity", "confidence", "open",
                          "opened_at", "opened_cycle", "escalated_at", "cleared_at",
                          "cleared_cycle", "cleared_reason", "evidence"});
      for (const auto& e : events) {
        write_csv_row(out, {std::to_string(e.id), csv_text(e.device_id), std::to_string(e.joint),
                            csv_text(e.kind), std::string(store::severity_name(e.severity)),
                            csv_number(e.confidence), e.is_open() ? "true" : "false",
                            iso_utc(e.opened_unix_s), optional_id_text(e.opened_cycle),
                            optional_time_text(e.escalated_unix_s),
                            optional_time_text(e.cleared_unix_s), optional_id_text(e.cleared_cycle),
                            csv_text(e.cleared_reason), csv_text(e.evidence.dump())});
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
        table.add_row(
            {std::to_string(e.id), e.device_id,
             e.joint == 0 ? std::string("device") : std::to_string(e.joint), e.kind,
             std::string(store::severity_name(e.severity)), report::format_fixed(e.confidence, 2),
             iso_utc(e.opened_unix_s), e.escalated_unix_s ? iso_utc(*e.escalated_unix_s) : "-",
             e.cleared_unix_s ? iso_utc(*e.cleared_unix_s) +
                                    (e.cleared_reason.empty() ? "" : " (" + e.cleared_reason + ")")
                              : "open"});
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
      ->check(CLI::NonNegativeNumber);
  command->add_option("--kind", options->kind, "Only this kind (e.g. sensor_gain)");
  add_time_options(*command, options->since, options->until);
  add_format_option(*command, options->format, {"table", "csv", "json", "jsonl"});
  command->callback([options] { run_faults(*options, std::cout); });
}

}  // namespace gravitas::daemon::cli
