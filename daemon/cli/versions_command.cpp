#include "daemon/cli/versions_command.hpp"

#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daemon/cli/cli_common.hpp"
#include "daemon/cli/output_format.hpp"
#include "daemon/cli/time_parse.hpp"
#include "daemon/report/calibration_json.hpp"
#include "daemon/report/text_table.hpp"
#include "daemon/store/calibration_versions.hpp"
#include "daemon/time/unix_time.hpp"
#include "estimator/joint_status.hpp"

namespace gravitas::daemon::cli {

namespace {

struct VersionsOptions {
  std::string db;
  std::string device;
  std::string at;
  std::string format;
};

using time::unix_seconds;

// One hand-over with its version and until when it was in effect.
struct Row {
  calibration::Handover handover;
  const calibration::Version* version = nullptr;
  bool in_effect = false;              ///< the version in effect now (or at --at)
  std::optional<double> until_unix_s;  ///< when the next accepted hand-over replaced it
};

// The hand-overs of the devices, oldest first, each with its version and the time it stopped
// being in effect; a refused hand-over was never in effect.
std::vector<Row> rows_of(
    const std::vector<calibration::Handover>& handovers,
    const std::map<std::pair<std::string, std::uint64_t>, calibration::Version>& versions) {
  std::vector<Row> rows;
  std::map<std::string, std::size_t> current;  // device -> index of the hand-over in effect
  for (const auto& h : handovers) {
    Row row;
    row.handover = h;
    const auto v = versions.find({h.device_id, h.version});
    row.version = v == versions.end() ? nullptr : &v->second;
    if (h.applied != calibration::ApplyStatus::kFailed) {
      if (const auto it = current.find(h.device_id); it != current.end()) {
        rows[it->second].until_unix_s = unix_seconds(h.handed_ns);
      }
      current[h.device_id] = rows.size();
    }
    rows.push_back(std::move(row));
  }
  for (const auto& [device, index] : current) rows[index].in_effect = true;
  return rows;
}

std::string gains_text(const calibration::Version* version) {
  if (version == nullptr) return "-";
  std::string text;
  for (const auto& joint : version->values.joints) {
    text += (text.empty() ? "" : " ") + std::to_string(joint.joint) + ":" +
            (std::isfinite(joint.gain_deg_per_v)
                 ? report::format_fixed(joint.gain_deg_per_v, 4) + "/" +
                       report::format_fixed(joint.offset_deg, 4)
                 : std::string(estimator::joint_status_name(joint.status)));
  }
  return text;
}

nlohmann::json row_json(const Row& row) {
  const auto& h = row.handover;
  nlohmann::json out{{"device_id", h.device_id},
                     {"version", h.version},
                     {"handed_at", json_time(unix_seconds(h.handed_ns))},
                     {"handed_unix_s", unix_seconds(h.handed_ns)},
                     {"activation", calibration::to_string(h.activation)},
                     {"applied", calibration::to_string(h.applied)},
                     {"reason", h.reason},
                     {"in_effect", row.in_effect},
                     {"in_effect_until", json_time(row.until_unix_s)}};
  if (row.version != nullptr) {
    out["calibrated_at"] = json_time(unix_seconds(row.version->calibrated_ns));
    out["cycle"] = row.version->cycle;
    out["model"] = row.version->model;
    auto& joints = out["joints"] = nlohmann::json::array();
    for (const auto& joint : row.version->values.joints) {
      joints.push_back({{"joint", joint.joint},
                        {"status", estimator::joint_status_name(joint.status)},
                        {"gain_deg_per_v", report::number_or_null(joint.gain_deg_per_v)},
                        {"offset_deg", report::number_or_null(joint.offset_deg)}});
    }
    out["gravity_model"] = report::gravity_model_to_json(row.version->values.gravity_model);
  }
  return out;
}

const std::vector<std::string> kCsvHeader{"device_id",     "version", "handed_at",    "activation",
                                          "applied",       "reason",  "in_effect",    "until",
                                          "calibrated_at", "cycle",   "gains_offsets"};

std::vector<std::string> fields(const Row& row, bool csv) {
  const auto& h = row.handover;
  const auto text = [csv](const std::string& s) { return csv ? csv_text(s) : s; };
  return {text(h.device_id),
          std::to_string(h.version),
          iso_time(unix_seconds(h.handed_ns)),
          std::string(calibration::to_string(h.activation)),
          std::string(calibration::to_string(h.applied)),
          text(h.reason),
          row.in_effect ? "yes" : "",
          row.until_unix_s ? iso_time(*row.until_unix_s) : "",
          row.version ? iso_time(unix_seconds(row.version->calibrated_ns)) : "",
          row.version ? std::to_string(row.version->cycle) : "",
          text(gains_text(row.version))};
}

void run_versions(const VersionsOptions& options, std::ostream& out) {
  const auto format = parse_output_format(options.format);
  const auto store = open_history(options.db);
  const auto device = optional_text(options.device);
  require_known_device(store, device);
  std::vector<std::string> devices;
  if (device) {
    devices.push_back(*device);
  } else {
    for (const auto& d : store.devices()) devices.push_back(d.device_id);
  }
  std::map<std::pair<std::string, std::uint64_t>, calibration::Version> versions;
  for (const auto& id : devices) {
    for (auto& v : store::calibration_versions(store, id)) {
      versions.emplace(std::make_pair(id, v.version), std::move(v));
    }
  }
  auto handovers = store::calibration_handovers(store, device.value_or(""));
  // --at T: the hand-overs up to T, and of them only the one in effect at T per device.
  const std::optional<double> at = optional_time(options.at, now_unix_s());
  if (at) {
    std::erase_if(handovers, [&](const auto& h) { return unix_seconds(h.handed_ns) > *at; });
  }
  auto rows = rows_of(handovers, versions);
  if (at) {
    std::erase_if(rows, [](const Row& row) { return !row.in_effect; });
  }
  switch (format) {
    case OutputFormat::kJson:
    case OutputFormat::kJsonl: {
      JsonRecordWriter writer(out, format);
      for (const auto& row : rows) writer.write(row_json(row));
      writer.finish();
      break;
    }
    case OutputFormat::kCsv:
      write_csv_row(out, kCsvHeader);
      for (const auto& row : rows) write_csv_row(out, fields(row, true));
      break;
    case OutputFormat::kTable: {
      using Align = report::TextTable::Align;
      report::TextTable table;
      for (const auto& name : kCsvHeader) {
        table.add_column(name, name == "version" || name == "cycle" ? Align::kRight : Align::kLeft);
      }
      for (const auto& row : rows) table.add_row(fields(row, false));
      out << table.render();
      if (rows.empty()) {
        std::cerr << "gravitas versions: no calibration was handed to "
                  << (device ? *device : std::string("any device"))
                  << (at ? " by then\n" : " yet\n");
      }
      break;
    }
  }
}

}  // namespace

void add_versions_command(CLI::App& app) {
  auto options = std::make_shared<VersionsOptions>();
  auto* command = app.add_subcommand(
      "versions",
      "Calibration versions handed to each device (after its calibration or by a rollback), "
      "and when each was in effect");
  add_database_option(*command, options->db);
  command->add_option("--device", options->device, "Only this device id");
  command->add_option("--at", options->at,
                      "Only the version in effect at this time (ISO 8601 or relative, e.g. "
                      "\"2 days ago\")");
  add_format_option(*command, options->format, {"table", "csv", "json", "jsonl"});
  add_time_zone_options(*command);
  command->callback([options] { run_versions(*options, std::cout); });
}

}  // namespace gravitas::daemon::cli
