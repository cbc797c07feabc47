#include "daemon/cli/drift_command.hpp"

#include <iostream>
#include <memory>

#include "daemon/cli/cli_common.hpp"
#include "daemon/cli/output_format.hpp"
#include "daemon/cli/record_json.hpp"
#include "daemon/cli/time_parse.hpp"
#include "daemon/program/program.hpp"
#include "daemon/report/text_table.hpp"

namespace gravitas::daemon::cli {

namespace {

struct DriftOptions {
  std::string db;
  std::string device;
  int joint = 0;
  std::vector<std::string> parameters;
  std::string since;
  std::string until;
  int baseline = 20;
  int recent = 5;
  double threshold = 3.0;
  std::string format;
};

std::string significant(double value) {
  if (!std::isfinite(value)) {
    return "-";
  }
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

const std::vector<std::string> kCsvHeader{"device_id",
                                          "joint",
                                          "parameter",
                                          "count",
                                          "first_at",
                                          "baseline",
                                          "baseline_std",
                                          "baseline_count",
                                          "latest",
                                          "latest_ci95_half_width",
                                          "latest_at",
                                          "change",
                                          "noise",
                                          "z",
                                          "beyond_noise",
                                          "slope_per_day",
                                          "slope_stderr_per_day",
                                          "drifting",
                                          "drift_onset_at"};

void run_drift(const DriftOptions& options, std::ostream& out) {
  const double now = now_unix_s();
  store::DriftRequest request;
  request.device_id = optional_text(options.device);
  if (options.joint > 0) request.joint = options.joint;
  for (const auto& name : options.parameters) {
    request.parameters.push_back(store::parse_drift_parameter(name));
  }
  request.since_unix_s = optional_time(options.since, now);
  request.until_unix_s = optional_time(options.until, now);
  request.settings.baseline_cycles = options.baseline;
  request.settings.recent_cycles = options.recent;
  request.settings.threshold_sigma = options.threshold;
  const auto format = parse_output_format(options.format);

  const auto store = open_history(options.db);
  require_known_device(store, request.device_id);
  const auto trends = store.drift(request);
  switch (format) {
    case OutputFormat::kJson:
    case OutputFormat::kJsonl: {
      JsonRecordWriter writer(out, format);
      for (const auto& trend : trends) {
        writer.write(drift_to_json(trend));
      }
      writer.finish();
      break;
    }
    case OutputFormat::kCsv:
      write_csv_row(out, kCsvHeader);
      for (const auto& t : trends) {
        write_csv_row(
            out, {csv_text(t.device_id), std::to_string(t.joint),
                  std::string(store::drift_parameter_name(t.parameter)), std::to_string(t.count),
                  t.count > 0 ? iso_time(t.first_unix_s) : std::string(), csv_number(t.baseline),
                  csv_number(t.baseline_std), std::to_string(t.baseline_count),
                  csv_number(t.latest), csv_number(t.latest_ci95_half_width),
                  t.count > 0 ? iso_time(t.latest_unix_s) : std::string(), csv_number(t.change),
                  csv_number(t.noise), csv_number(t.z), t.beyond_noise ? "true" : "false",
                  csv_number(t.slope_per_day), csv_number(t.slope_stderr_per_day),
                  t.drifting ? "true" : "false",
                  t.drift_onset_unix_s ? iso_time(*t.drift_onset_unix_s) : std::string()});
      }
      break;
    case OutputFormat::kTable: {
      using Align = report::TextTable::Align;
      report::TextTable table;
      for (const auto& [header, align] :
           std::vector<std::pair<std::string, Align>>{{"device_id", Align::kLeft},
                                                      {"joint", Align::kRight},
                                                      {"parameter", Align::kLeft},
                                                      {"n", Align::kRight},
                                                      {"baseline", Align::kRight},
                                                      {"sigma", Align::kRight},
                                                      {"latest", Align::kRight},
                                                      {"recent", Align::kRight},
                                                      {"change", Align::kRight},
                                                      {"z", Align::kRight},
                                                      {"slope/day", Align::kRight},
                                                      {"beyond", Align::kLeft},
                                                      {"drift_since", Align::kLeft}}) {
        table.add_column(header, align);
      }
      for (const auto& t : trends) {
        table.add_row({t.device_id, std::to_string(t.joint),
                       std::string(store::drift_parameter_name(t.parameter)),
                       std::to_string(t.count), significant(t.baseline), significant(t.sigma),
                       significant(t.latest), significant(t.recent), significant(t.change),
                       report::format_fixed(t.z, 1), significant(t.slope_per_day),
                       t.beyond_noise ? "YES" : "no",
                       t.drift_onset_unix_s ? iso_time(*t.drift_onset_unix_s) : "-"});
      }
      out << table.render();
      if (trends.empty()) {
        std::cerr << "gravitas drift: no results match\n";
      }
      break;
    }
  }
}

}  // namespace

void add_drift_command(CLI::App& app) {
  auto options = std::make_shared<DriftOptions>();
  auto* command = app.add_subcommand(
      "drift",
      "Trend of each parameter of converged results: baseline, latest, change, slope per day, "
      "whether the change is beyond noise, and when a drift started");
  add_database_option(*command, options->db);
  command->add_option("--device", options->device, "Only this device id");
  command->add_option("--joint", options->joint, "Only this joint (1-based)")
      ->check(program::at_least(1));
  command
      ->add_option("--param", options->parameters,
                   "Parameter(s): gain, offset, gravity_moment, inertia, coulomb, viscous, "
                   "residual (default: all)")
      ->delimiter(',')
      ->check(CLI::IsMember({"gain", "offset", "gravity_moment", "inertia", "coulomb", "viscous",
                             "residual", "gain_deg_per_v", "offset_deg", "gravity_moment_n_m",
                             "inertia_kg_m2", "coulomb_friction_n_m",
                             "viscous_friction_n_m_s_per_rad", "torque_residual_rms_n_m"}));
  add_time_options(*command, options->since, options->until);
  command
      ->add_option("--baseline", options->baseline,
                   "Number of first converged cycles that define the baseline")
      ->check(program::at_least(1))
      ->capture_default_str();
  command
      ->add_option("--recent", options->recent,
                   "Number of last converged cycles whose mean is compared with the baseline")
      ->check(program::at_least(1))
      ->capture_default_str();
  command
      ->add_option("--threshold", options->threshold,
                   "Change beyond this many noise standard deviations is reported")
      ->check(program::greater_than_zero())
      ->capture_default_str();
  add_format_option(*command, options->format, {"table", "csv", "json", "jsonl"});
  add_time_zone_options(*command);
  command->callback([options] { run_drift(*options, std::cout); });
}

}  // namespace gravitas::daemon::cli
