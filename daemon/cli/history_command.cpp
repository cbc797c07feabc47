#include "daemon/cli/history_command.hpp"

#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "daemon/cli/cli_common.hpp"
#include "daemon/cli/joint_rows.hpp"
#include "daemon/cli/output_format.hpp"
#include "daemon/cli/record_json.hpp"
#include "daemon/cli/time_parse.hpp"
#include "daemon/program/program.hpp"
#include "daemon/report/calibration_table.hpp"
#include "daemon/report/text_table.hpp"
#include "daemon/store/rebaseline_marks.hpp"
#include "estimator/joint_status.hpp"

namespace gravitas::daemon::cli {

namespace {

struct HistoryOptions {
  std::string db;
  std::string device;
  int joint = 0;
  std::string since;
  std::string until;
  std::string status;
  std::int64_t limit = 0;
  std::string format;
};

// The table streams with fixed column widths so that a long history needs no buffering; the
// time column is as wide as a time in the chosen zone.
constexpr const char* kTableRow = "%8s  %-*s  %-12s  %5s  %-13s  %12s  %9s  %12s  %9s  %8s  %10s\n";

int time_width() { return static_cast<int>(iso_time(0.0).size()); }

void print_table_header(std::ostream& out) {
  char line[256];
  std::snprintf(line, sizeof line, kTableRow, "cycle", time_width(), "started_at", "device_id",
                "joint", "status", "gain[deg/V]", "+/-95%", "offset[deg]", "+/-95%", "conv[s]",
                "resid[Nm]");
  out << line;
}

void print_table_row(std::ostream& out, const store::HistoryRow& row) {
  const auto& r = row.result;
  char line[512];
  std::snprintf(line, sizeof line, kTableRow, std::to_string(row.cycle).c_str(), time_width(),
                iso_time(row.started_unix_s).c_str(), row.device_id.c_str(),
                std::to_string(r.joint).c_str(),
                std::string(estimator::joint_status_name(r.status)).c_str(),
                report::format_fixed(r.gain_deg_per_v, 4).c_str(),
                report::format_fixed(report::half_width(r.gain_ci95_deg_per_v), 4).c_str(),
                report::format_fixed(r.offset_deg, 4).c_str(),
                report::format_fixed(report::half_width(r.offset_ci95_deg), 4).c_str(),
                report::format_fixed(r.converged_after_s, 2).c_str(),
                report::format_fixed(r.torque_residual_rms_n_m, 6).c_str());
  out << line;
}

// The table shows each re-baseline mark of the shown devices (and joint) as a line among the
// rows, in time order: before the first cycle that started after it.
class MarkLines {
 public:
  MarkLines(const store::HistoryReader& store, const store::HistoryFilter& filter) {
    for (auto& mark : store::rebaseline_marks(store, filter.device_id.value_or(""))) {
      const bool joint_shown = !filter.joint || mark.joint == 0 || mark.joint == *filter.joint;
      const bool in_window = (!filter.since_unix_s || mark.time_unix_s >= *filter.since_unix_s) &&
                             (!filter.until_unix_s || mark.time_unix_s <= *filter.until_unix_s);
      if (joint_shown && in_window) marks_.push_back(std::move(mark));
    }
    skip_older_ = filter.limit.has_value();  // --limit: only marks from the first shown row on
  }

  void print_until(std::ostream& out, double time_unix_s) {
    for (; next_ < marks_.size() && marks_[next_].time_unix_s <= time_unix_s; ++next_) {
      if (!skip_older_) print(out, marks_[next_]);
    }
    skip_older_ = false;
  }

  void print_rest(std::ostream& out) {
    if (!skip_older_) print_until(out, std::numeric_limits<double>::infinity());
  }

 private:
  static void print(std::ostream& out, const store::RebaselineMark& mark) {
    out << "--- " << iso_time(mark.time_unix_s) << ' ' << mark.device_id << ' '
        << (mark.joint == 0 ? std::string("all joints") : "joint " + std::to_string(mark.joint))
        << " re-baselined: " << (mark.reason.empty() ? "(no reason given)" : mark.reason) << '\n';
  }

  std::vector<store::RebaselineMark> marks_;
  std::size_t next_ = 0;
  bool skip_older_ = false;
};

void run_history(const HistoryOptions& options, std::ostream& out) {
  const double now = now_unix_s();
  store::HistoryFilter filter;
  filter.device_id = optional_text(options.device);
  if (options.joint > 0) filter.joint = options.joint;
  filter.since_unix_s = optional_time(options.since, now);
  filter.until_unix_s = optional_time(options.until, now);
  if (!options.status.empty()) filter.status = estimator::parse_joint_status(options.status);
  if (options.limit > 0) filter.limit = options.limit;
  const auto format = parse_output_format(options.format);

  const auto store = open_history(options.db);
  require_known_device(store, filter.device_id);
  std::size_t rows = 0;
  switch (format) {
    case OutputFormat::kJson:
    case OutputFormat::kJsonl: {
      JsonRecordWriter writer(out, format);
      std::string text;
      store.for_each_history_row(filter, [&](const store::HistoryRow& row) {
        text.clear();
        append_history_row_json(text, row);
        writer.write_text(text);
        ++rows;
      });
      writer.finish();
      break;
    }
    case OutputFormat::kCsv:
      write_csv_row(out, history_csv_header());
      store.for_each_history_row(filter, [&](const store::HistoryRow& row) {
        write_csv_row(out, history_csv_fields(row));
        ++rows;
      });
      break;
    case OutputFormat::kTable: {
      print_table_header(out);
      MarkLines marks(store, filter);
      store.for_each_history_row(filter, [&](const store::HistoryRow& row) {
        marks.print_until(out, row.started_unix_s);
        print_table_row(out, row);
        ++rows;
      });
      marks.print_rest(out);
      if (rows == 0) {
        std::cerr << "gravitas history: no results match\n";
      }
      break;
    }
  }
}

std::vector<std::string> joint_status_names() {
  std::vector<std::string> names;
  for (const auto& entry : estimator::kJointStatusNames) {
    names.emplace_back(entry.second);
  }
  return names;
}

}  // namespace

void add_history_command(CLI::App& app) {
  auto options = std::make_shared<HistoryOptions>();
  auto* command = app.add_subcommand(
      "history",
      "Per-joint calibration results over time, oldest first; the table also "
      "shows re-baseline marks as '--- TIME DEVICE joint N re-baselined: REASON'");
  add_database_option(*command, options->db);
  command->add_option("--device", options->device, "Only this device id");
  command->add_option("--joint", options->joint, "Only this joint (1-based)")
      ->check(program::at_least(1));
  add_time_options(*command, options->since, options->until);
  command->add_option("--status", options->status, "Only results with this joint status")
      ->check(CLI::IsMember(joint_status_names()));
  command->add_option("--limit", options->limit, "Only the newest N results (printed oldest first)")
      ->check(program::at_least(1));
  add_format_option(*command, options->format, {"table", "csv", "json", "jsonl"});
  add_time_zone_options(*command);
  command->callback([options] { run_history(*options, std::cout); });
}

}  // namespace gravitas::daemon::cli
