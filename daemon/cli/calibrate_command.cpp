#include "daemon/cli/calibrate_command.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/cli/calibration_progress.hpp"
#include "daemon/cli/joint_rows.hpp"
#include "daemon/cli/output_format.hpp"
#include "daemon/program/program.hpp"
#include "daemon/report/calibration_json.hpp"
#include "daemon/report/calibration_table.hpp"
#include "daemon/report/trace_names.hpp"
#include "daemon/report/trial_table.hpp"
#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/unit_variation.hpp"

namespace gravitas::daemon::cli {
namespace {

struct CalibrateOptions {
  std::string device = "two-link";
  std::uint64_t seed = 1;
  int trials = 1;
  estimator::Method method = estimator::Method::kDefault;
  std::string format = "table";
  std::string trace;
  bool quiet = false;
  bool manufactured = false;
};

void write_trace(const std::string& path, const std::vector<estimator::CalibrationResult>& runs) {
  std::ofstream out(path);
  if (!out) {
    throw std::invalid_argument("--trace: cannot open '" + path +
                                "' for writing; check the directory exists and is writable");
  }
  // One column per parameter name: the names of every phase, in order of first appearance; a
  // row fills its phase's columns and leaves the others empty.
  std::vector<std::string> columns;
  std::map<std::pair<std::string, std::size_t>, std::vector<std::size_t>> layout;
  for (const auto& run : runs) {
    for (const auto& p : run.trace) {
      auto& slots = layout[{p.phase, p.parameters.size()}];
      if (!slots.empty() || p.parameters.empty()) continue;
      for (const auto& name :
           report::trace_parameter_names(run.method, p.phase, p.parameters.size())) {
        const std::string column = p.phase + "_" + name;
        const auto at = std::find(columns.begin(), columns.end(), column);
        slots.push_back(static_cast<std::size_t>(at - columns.begin()));
        if (at == columns.end()) columns.push_back(column);
      }
    }
  }
  out << "trial,seed,phase,joint,time_s";
  for (const auto& column : columns) out << ',' << column;
  out << '\n';
  for (std::size_t t = 0; t < runs.size(); ++t) {
    for (const auto& p : runs[t].trace) {
      std::vector<std::string> fields(columns.size());
      const auto& slots = layout[{p.phase, p.parameters.size()}];
      for (std::size_t i = 0; i < p.parameters.size(); ++i) {
        fields[slots[i]] = csv_number(p.parameters[i]);
      }
      out << t + 1 << ',' << runs[t].seed << ',' << p.phase << ',' << p.joint << ','
          << csv_number(p.time_s);
      for (const auto& field : fields) out << ',' << field;
      out << '\n';
    }
  }
  if (!out) throw std::runtime_error("--trace: writing '" + path + "' failed");
}

// A trial's rows: one per joint, after the trial's context columns.
const std::vector<std::string> kContextColumns{"trial", "seed", "device", "method", "cycle_status"};

void print(const std::vector<estimator::CalibrationResult>& runs, OutputFormat format,
           std::ostream& out) {
  report::JsonOptions json;
  json.include_trace = false;
  switch (format) {
    case OutputFormat::kJson:
      out << (runs.size() == 1 ? report::to_json(runs.front(), json)
                               : report::trials_to_json(runs, json))
                 .dump()
          << '\n';
      break;
    case OutputFormat::kJsonl: {
      JsonRecordWriter writer(out, format);
      for (std::size_t t = 0; t < runs.size(); ++t) {
        for (const auto& joint : runs[t].joints) {
          auto row = report::joint_to_json(joint);
          row["trial"] = t + 1;
          row["seed"] = runs[t].seed;
          row["device"] = runs[t].device;
          row["method"] = runs[t].method;
          row["cycle_status"] = runs[t].status;
          writer.write(row);
        }
      }
      writer.finish();
      break;
    }
    case OutputFormat::kCsv: {
      auto header = kContextColumns;
      header.insert(header.end(), joint_csv_header().begin(), joint_csv_header().end());
      write_csv_row(out, header);
      for (std::size_t t = 0; t < runs.size(); ++t) {
        for (const auto& joint : runs[t].joints) {
          std::vector<std::string> fields{std::to_string(t + 1), std::to_string(runs[t].seed),
                                          csv_text(runs[t].device), csv_text(runs[t].method),
                                          csv_text(runs[t].status)};
          const auto columns = joint_csv_fields(joint);
          fields.insert(fields.end(), columns.begin(), columns.end());
          write_csv_row(out, fields);
        }
      }
      break;
    }
    case OutputFormat::kTable:
      out << (runs.size() == 1 ? report::render_calibration_table(runs.front())
                               : report::render_trial_table(runs));
      break;
  }
}

void run(const CalibrateOptions& o) {
  if (o.trials < 1) throw std::invalid_argument("--trials must be at least 1");
  const plant::DeviceModel device = plant::load_device(o.device);
  const estimator::CalibrationModel model =
      estimator::make_calibration_model(device.description, estimator::options_for(o.method));
  estimator::CalibrationData data;
  std::vector<estimator::CalibrationResult> runs;
  std::optional<TerminalProgress> progress;
  if (progress_wanted(o.quiet)) {
    progress.emplace(std::cerr, o.trials);
  }
  for (int t = 0; t < o.trials; ++t) {
    const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(t);
    plant::SimulatedHand hand(o.manufactured ? plant::manufacture_unit(device, seed) : device,
                              seed);
    const auto start = std::chrono::steady_clock::now();
    if (progress) {
      progress->start_trial(t + 1);
    }
    estimator::CalibrationResult r =
        estimator::calibrate(model, data, hand, {}, progress ? &*progress : nullptr);
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.seed = seed;
    for (auto& j : r.joints) {
      j.true_gain_deg_per_v = hand.true_gain_deg_per_v(j.joint - 1);
      j.true_offset_deg = hand.true_offset_deg(j.joint - 1);
    }
    runs.push_back(std::move(r));
  }
  if (progress) {
    progress->clear();
  }
  if (!o.trace.empty()) write_trace(o.trace, runs);
  print(runs, parse_output_format(o.format), std::cout);
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto options = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Run the full self-calibration on a simulated device and print the result");
  cmd->add_option("--device", options->device,
                  "Device model: two-link, six-dof or a TOML file (default two-link)");
  cmd->add_option("--seed", options->seed, "Seed of the simulated device (default 1)");
  cmd->add_option("--trials", options->trials,
                  "Seeded trials (seed, seed + 1, ...); more than one prints the paper's Table 1")
      ->check(program::at_least(1));
  // Checked against the names, then parsed once here: the rest sees estimator::Method.
  cmd->add_option_function<std::string>(
         "--method",
         [options](const std::string& name) {
           options->method = *estimator::method_from_string(name);
         },
         "paper (degree 2, no refinement) or default")
      ->check(CLI::IsMember({"paper", "default"}));
  add_format_option(*cmd, options->format, {"table", "csv", "json", "jsonl"});
  cmd->add_option("--trace", options->trace,
                  "Write the parameter evolution (the paper's Figure 1) to this CSV file");
  cmd->add_flag("--manufactured", options->manufactured,
                "Each trial's seed is also its unit (manufacturing variation within the model's "
                "tolerances, as gravitasd and the harness run); without it every trial is the "
                "nominal unit with its own noise");
  cmd->add_flag("--quiet,-q", options->quiet,
                "No progress line on stderr (shown only when stderr is a terminal)");
  cmd->callback([options]() { run(*options); });
}

}  // namespace gravitas::daemon::cli
