#include "daemon/cli/calibrate_command.hpp"

#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/cli/calibration_progress.hpp"
#include "daemon/report/calibration_json.hpp"
#include "daemon/report/calibration_table.hpp"
#include "daemon/report/trial_table.hpp"
#include "estimator/calibration.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"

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
};

void write_trace(const std::string& path, const std::vector<estimator::CalibrationResult>& runs) {
  std::ofstream out(path);
  if (!out) {
    throw std::invalid_argument("--trace: cannot open '" + path +
                                "' for writing; check the directory exists and is writable");
  }
  out << "trial,seed,phase,joint,time_s,parameters...\n";
  for (std::size_t t = 0; t < runs.size(); ++t) {
    for (const auto& p : runs[t].trace) {
      out << t + 1 << ',' << runs[t].seed << ',' << p.phase << ',' << p.joint << ',' << p.time_s;
      for (const double v : p.parameters) out << ',' << v;
      out << '\n';
    }
  }
  if (!out) throw std::runtime_error("--trace: writing '" + path + "' failed");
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
    plant::SimulatedHand hand(device, seed);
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
  report::JsonOptions json;
  json.include_trace = false;
  if (o.format == "json") {
    if (runs.size() == 1) {
      std::cout << report::to_json(runs.front(), json).dump(2) << '\n';
    } else {
      std::cout << report::trials_to_json(runs, json).dump(2) << '\n';
    }
  } else if (runs.size() == 1) {
    std::cout << report::render_calibration_table(runs.front());
  } else {
    std::cout << report::render_trial_table(runs);
  }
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
      ->check(CLI::PositiveNumber);
  // Checked against the names, then parsed once here: the rest sees estimator::Method.
  cmd->add_option_function<std::string>(
         "--method",
         [options](const std::string& name) {
           options->method = *estimator::method_from_string(name);
         },
         "paper (degree 2, no refinement) or default")
      ->check(CLI::IsMember({"paper", "default"}));
  cmd->add_option("--format", options->format, "table or json")
      ->check(CLI::IsMember({"table", "json"}));
  cmd->add_option("--trace", options->trace,
                  "Write the parameter evolution (the paper's Figure 1) to this CSV file");
  cmd->add_flag("--quiet,-q", options->quiet,
                "No progress line on stderr (shown only when stderr is a terminal)");
  cmd->callback([options]() { run(*options); });
}

}  // namespace gravitas::daemon::cli
