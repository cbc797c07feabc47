#include "daemon/cli/show_command.hpp"

#include <iostream>
#include <map>
#include <memory>

#include "daemon/cli/cli_common.hpp"
#include "daemon/cli/joint_rows.hpp"
#include "daemon/cli/output_format.hpp"
#include "daemon/cli/record_json.hpp"
#include "daemon/program/program.hpp"
#include "daemon/report/calibration_table.hpp"
#include "daemon/report/text_table.hpp"

namespace gravitas::daemon::cli {

namespace {

struct ShowOptions {
  std::string db;
  std::int64_t cycle = 0;
  std::string format;
  bool trace = false;
};

// A quick check's outcome per joint, as stored (the "joints" of the check's JSON).
void print_check(const store::StoredCycle& cycle, std::ostream& out) {
  out << "quick check: status " << cycle.result.status << ", sim "
      << report::format_fixed(cycle.result.sim_time_s, 1) << " s\n";
  report::TextTable table;
  using Align = report::TextTable::Align;
  table.add_column("joint", Align::kRight);
  table.add_column("verdict", Align::kLeft);
  table.add_column("cause", Align::kLeft);
  table.add_column("reason", Align::kLeft);
  for (const auto& joint : cycle.check_joints) {
    const bool checked = joint.value("checked", false);
    const bool passed = joint.value("passed", true);
    const std::string reason = joint.value("reason", "");
    table.add_row({std::to_string(joint.value("joint", 0)),
                   !checked ? "unobservable" : (passed ? "passed" : "failed"),
                   joint.value("cause", "none"), reason.empty() ? "-" : reason});
  }
  out << table.render();
}

void print_trace(const store::StoredCycle& cycle, bool with_trace, std::ostream& out) {
  if (cycle.trace_dropped) {
    out << "trace: removed by the retention policy\n";
  } else {
    std::map<std::pair<std::string, int>, std::pair<std::size_t, double>> series;
    for (const auto& point : cycle.result.trace) {
      auto& entry = series[{point.phase, point.joint}];
      ++entry.first;
      entry.second = point.time_s;
    }
    out << "trace: " << cycle.result.trace.size() << " points";
    for (const auto& [key, entry] : series) {
      out << "; " << key.first << " joint " << key.second << ": " << entry.first << " points to "
          << report::format_fixed(entry.second, 2) << " s";
    }
    out << (with_trace ? "" : " (gravitas plot convergence draws it)") << "\n";
    if (with_trace) {
      for (const auto& point : cycle.result.trace) {
        out << "  " << report::format_fixed(point.time_s, 3) << " s  " << point.phase << " joint "
            << point.joint << ":";
        for (const double value : point.parameters) {
          out << ' ' << report::format_fixed(value, 6);
        }
        out << '\n';
      }
    }
  }
}

// A paced cycle's figures (cycles.pace_json), one line; nothing for a cycle not paced.
void print_pace(const store::StoredCycle& cycle, std::ostream& out) {
  if (!cycle.pace.is_object()) {
    return;
  }
  const auto us = [&](const char* key) {
    return report::format_fixed(cycle.pace.value(key, 0.0) * 1e6, 1) + " us";
  };
  out << "paced: " << cycle.pace.value("misses", 0) << " of " << cycle.pace.value("periods", 0)
      << " deadlines missed (" << cycle.pace.value("braked_misses", 0)
      << " more while braked), jitter p50 " << us("jitter_p50_s") << " p99 " << us("jitter_p99_s")
      << " max " << us("jitter_max_s") << ", worst read-to-write " << us("worst_read_to_write_s")
      << ", "
      << (cycle.pace.value("sched_fifo", false)
              ? "SCHED_FIFO " + std::to_string(cycle.pace.value("priority", 0))
              : std::string("normal priority"))
      << (cycle.pace.value("memory_locked", false) ? ", memory locked" : "") << "\n";
}

void print_table(const store::StoredCycle& cycle, const std::vector<store::HealthVerdict>& verdicts,
                 bool with_trace, std::ostream& out) {
  out << "cycle " << cycle.id << "  device_id " << cycle.device_id << "  started "
      << iso_time(cycle.started_unix_s) << "  ended " << iso_time(cycle.ended_unix_s);
  if (cycle.run) {
    out << "  run " << *cycle.run;
  }
  out << "  kind " << estimator::to_string(cycle.kind);
  out << "\nsettings " << cycle.settings.dump() << "\n";
  print_pace(cycle, out);
  if (cycle.result.interrupted) {
    out << "interrupted (" << estimator::to_string(cycle.result.interruption) << ") at "
        << report::format_fixed(cycle.result.interrupted_at_s, 3)
        << " s of device time: " << cycle.result.interruption_reason
        << "\nno estimates: an interrupted calibration claims nothing about the device\n";
  } else if (cycle.kind == store::CycleKind::kCheck) {
    print_check(cycle, out);  // a check records no trace
  } else {
    out << report::render_calibration_table(cycle.result);
    print_trace(cycle, with_trace, out);
  }
  if (verdicts.empty()) {
    out << "verdicts: none stored\n";
    return;
  }
  report::TextTable table;
  using Align = report::TextTable::Align;
  table.add_column("joint", Align::kRight);
  table.add_column("severity", Align::kLeft);
  table.add_column("hypotheses", Align::kLeft);
  table.add_column("message", Align::kLeft);
  for (const auto& verdict : verdicts) {
    std::string hypotheses;
    for (const auto& hypothesis : verdict.hypotheses) {
      hypotheses += (hypotheses.empty() ? "" : ", ") + hypothesis.kind + " " +
                    report::format_fixed(hypothesis.confidence, 2);
    }
    table.add_row({verdict.joint == 0 ? std::string("device") : std::to_string(verdict.joint),
                   std::string(store::severity_name(verdict.severity)),
                   hypotheses.empty() ? "-" : hypotheses,
                   verdict.message.empty() ? "-" : verdict.message});
  }
  out << "verdicts:\n" << table.render();
}

// The rows of a cycle: a calibration's are its history rows (as `gravitas history` prints them);
// a quick check's are its joints' outcomes.
void print_rows_jsonl(const store::StoredCycle& cycle, std::ostream& out) {
  JsonRecordWriter writer(out, OutputFormat::kJsonl);
  for (const auto& row : history_rows(cycle)) {
    writer.write(history_row_to_json(row));
  }
  if (cycle.kind == store::CycleKind::kCheck && cycle.check_joints.is_array()) {
    for (auto joint : cycle.check_joints) {
      joint["cycle"] = cycle.id;
      joint["device_id"] = cycle.device_id;
      writer.write(joint);
    }
  }
  writer.finish();
}

void print_rows_csv(const store::StoredCycle& cycle, std::ostream& out) {
  if (cycle.kind != store::CycleKind::kCheck) {
    write_csv_row(out, history_csv_header());
    for (const auto& row : history_rows(cycle)) {
      write_csv_row(out, history_csv_fields(row));
    }
    return;
  }
  write_csv_row(out, {"cycle", "device_id", "joint", "checked", "passed", "cause", "reason"});
  for (const auto& joint : cycle.check_joints) {
    write_csv_row(
        out,
        {std::to_string(cycle.id), csv_text(cycle.device_id),
         std::to_string(joint.value("joint", 0)), joint.value("checked", false) ? "true" : "false",
         joint.value("passed", true) ? "true" : "false", csv_text(joint.value("cause", "none")),
         csv_text(joint.value("reason", ""))});
  }
}

void run_show(const ShowOptions& options, std::ostream& out) {
  const auto store = open_history(options.db);
  const auto cycle = store.cycle(options.cycle, true);
  if (!cycle) {
    throw std::invalid_argument("no cycle " + std::to_string(options.cycle) + " in " +
                                store.path().string() + " (it holds " +
                                std::to_string(store.cycle_count()) +
                                " cycles; `gravitas history` lists them)");
  }
  const auto verdicts = store.verdicts({.cycle = options.cycle});
  switch (parse_output_format(options.format)) {
    case OutputFormat::kJson:
      out << stored_cycle_to_json(*cycle, verdicts, options.trace)
                 .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
          << '\n';
      break;
    case OutputFormat::kJsonl:
      print_rows_jsonl(*cycle, out);
      break;
    case OutputFormat::kCsv:
      print_rows_csv(*cycle, out);
      break;
    case OutputFormat::kTable:
      print_table(*cycle, verdicts, options.trace, out);
      break;
  }
}

}  // namespace

void add_show_command(CLI::App& app) {
  auto options = std::make_shared<ShowOptions>();
  auto* command = app.add_subcommand("show", "One stored calibration cycle in full");
  command->add_option("CYCLE", options->cycle, "Cycle number (from `gravitas history`)")
      ->required()
      ->check(program::at_least(1));
  add_database_option(*command, options->db);
  add_format_option(*command, options->format, {"table", "csv", "json", "jsonl"});
  add_time_zone_options(*command);
  command->add_flag("--trace", options->trace,
                    "Include the parameter trace (the data of the paper's Figure 1)");
  command->callback([options] { run_show(*options, std::cout); });
}

}  // namespace gravitas::daemon::cli
