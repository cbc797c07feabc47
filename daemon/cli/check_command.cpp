#include "daemon/cli/check_command.hpp"

#include <chrono>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "daemon/cli/cli_common.hpp"
#include "daemon/cli/output_format.hpp"
#include "daemon/report/calibration_json.hpp"
#include "daemon/report/check_json.hpp"
#include "daemon/report/text_table.hpp"
#include "estimator/calibration.hpp"
#include "estimator/quick_check.hpp"
#include "plant/device_loader.hpp"
#include "plant/fault.hpp"
#include "plant/simulated_hand.hpp"

namespace gravitas::daemon::cli {
namespace {

// Offset of the noise seed of the plant the check runs on from the calibration's.
constexpr std::uint64_t kLaterNoiseSeed = 1000003;

struct CheckOptions {
  std::string device = "two-link";
  std::uint64_t seed = 1;
  std::optional<plant::FaultKind> fault;
  std::optional<double> magnitude;
  int joint = 1;
  std::string format = "table";
};

estimator::CheckResult timed_check(const estimator::CalibrationModel& model,
                                   estimator::QuickCheckData& data, plant::SimulatedHand& hand,
                                   const estimator::CalibrationResult& calibration,
                                   const estimator::CheckResult* reference) {
  const auto start = std::chrono::steady_clock::now();
  estimator::CheckResult r =
      estimator::check(model, estimator::quick_check_options_for(model.description), data, hand,
                       calibration, reference);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

// One row per joint of each sweep: the reference, then the check, each row the joint object of
// the check JSON after a "sweep" field (csv: sweep, joint, then the other keys in name order).
void print_rows(const estimator::CheckResult& reference, const estimator::CheckResult& check,
                OutputFormat format, std::ostream& out) {
  std::vector<nlohmann::json> rows;
  for (const auto& [sweep, result] :
       {std::pair<const char*, const estimator::CheckResult*>{"reference", &reference},
        {"check", &check}}) {
    const nlohmann::json sweep_json = report::to_json(*result);
    for (const auto& joint : sweep_json.at("joints")) {
      nlohmann::json row = nlohmann::json::object();
      row["sweep"] = sweep;
      row.update(joint);
      rows.push_back(std::move(row));
    }
  }
  if (format == OutputFormat::kJsonl) {
    for (const auto& row : rows) out << row.dump() << '\n';
    return;
  }
  if (rows.empty()) return;
  std::vector<std::string> header{"sweep", "joint"};
  for (const auto& [key, value] : rows.front().items()) {
    if (key != "sweep" && key != "joint") header.push_back(key);
  }
  write_csv_row(out, header);
  for (const auto& row : rows) {
    std::vector<std::string> fields;
    for (const auto& key : header) {
      const auto& v = row.contains(key) ? row.at(key) : nlohmann::json();
      fields.push_back(v.is_null()      ? std::string()
                       : v.is_string()  ? csv_text(v.get<std::string>())
                       : v.is_boolean() ? std::string(v.get<bool>() ? "true" : "false")
                       : v.is_number()  ? csv_number(v.get<double>())
                                        : csv_text(v.dump()));
    }
    write_csv_row(out, fields);
  }
}

void run(const CheckOptions& o) {
  const plant::DeviceModel device = plant::load_device(o.device);
  const int joints = device.description.joint_count();
  std::optional<plant::FaultSpec> fault;
  if (o.fault) {
    if (o.joint < 1 || o.joint > joints) {
      throw std::invalid_argument("--joint " + std::to_string(o.joint) + ": the device '" +
                                  device.description.name + "' has joints 1 to " +
                                  std::to_string(joints));
    }
    if (plant::fault_takes_magnitude(*o.fault) != o.magnitude.has_value()) {
      throw std::invalid_argument(
          "--fault " + std::string(plant::to_string(*o.fault)) +
          (o.magnitude ? " takes no --magnitude" : " needs a --magnitude (e.g. 0.005 for a gain)"));
    }
    fault = plant::FaultSpec{};
    fault->kind = *o.fault;
    fault->joint = o.joint - 1;
    fault->magnitude = o.magnitude.value_or(0.0);
  } else if (o.magnitude) {
    throw std::invalid_argument("--magnitude needs a --fault to apply to");
  }
  const estimator::CalibrationModel model = estimator::make_calibration_model(
      device.description, estimator::options_for(estimator::Method::kDefault));
  plant::SimulatedHand hand(device, o.seed);
  estimator::CalibrationData data;
  const auto start = std::chrono::steady_clock::now();
  estimator::CalibrationResult calibration = estimator::calibrate(model, data, hand);
  calibration.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  calibration.seed = o.seed;
  estimator::QuickCheckData check_data;
  // The reference sweep belongs to the calibration: taken at once, on the device it calibrated.
  estimator::CheckResult reference = timed_check(model, check_data, hand, calibration, nullptr);
  reference.seed = o.seed;
  // The device some time later, at rest: a fresh plant of the same unit with other noise, as
  // gravitasd builds each cycle's plant.
  plant::SimulatedHand later(device, o.seed + kLaterNoiseSeed);
  if (fault) later.inject(*fault);
  // Without a usable reference there is nothing to compare with: the result says so.
  estimator::CheckResult result = timed_check(model, check_data, later, calibration,
                                              reference.status == "ok" ? &reference : nullptr);
  result.seed = o.seed;
  if (reference.status != "ok") result.needs_calibration = true;
  const OutputFormat format = parse_output_format(o.format);
  if (format == OutputFormat::kCsv || format == OutputFormat::kJsonl) {
    print_rows(reference, result, format, std::cout);
  } else if (format == OutputFormat::kJson) {
    report::JsonOptions json;
    json.include_trace = false;
    std::cout << nlohmann::json{{"calibration", report::to_json(calibration, json)},
                                {"reference", report::to_json(reference)},
                                {"check", report::to_json(result)}}
                     .dump()
              << '\n';
  } else {
    std::cout << "calibration: status " << calibration.status << ", sim "
              << report::format_fixed(calibration.sim_time_s, 1) << " s\n";
    std::cout << report::render_check_table(reference);
    if (fault) {
      std::cout << "injected " << plant::to_string(fault->kind) << " on joint " << o.joint;
      if (o.magnitude) std::cout << ", magnitude " << *o.magnitude;
      std::cout << '\n';
    }
    std::cout << report::render_check_table(result);
  }
  if (result.needs_calibration) throw ExitStatus{kCalibrationDueExitCode};
}

}  // namespace

void add_check_command(CLI::App& app) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Quick check of a simulated device: calibrate, take the reference sweep, optionally inject "
      "a fault, check; exits 3 when a full calibration is due");
  cmd->add_option("--device", options->device,
                  "Device model: two-link, six-dof or a TOML file (default two-link)");
  cmd->add_option("--seed", options->seed, "Seed of the simulated device (default 1)");
  // Checked against the names, then parsed once here: the rest sees plant::FaultKind.
  std::vector<std::string> kinds;
  for (int k = 0; k <= static_cast<int>(plant::FaultKind::kMotorTorque); ++k) {
    kinds.emplace_back(plant::to_string(static_cast<plant::FaultKind>(k)));
  }
  cmd->add_option_function<std::string>(
         "--fault",
         [options](const std::string& name) {
           options->fault = plant::fault_kind_from_string(name);
         },
         "Fault injected after the reference sweep (sensor_gain, sensor_offset, motor_torque, ...)")
      ->check(CLI::IsMember(kinds));
  cmd->add_option_function<double>(
      "--magnitude", [options](double m) { options->magnitude = m; },
      "Magnitude of the fault, in its kind's unit (docs/PLANT.md)");
  cmd->add_option("--joint", options->joint, "1-based joint of the fault (default 1)");
  add_format_option(*cmd, options->format, {"table", "csv", "json", "jsonl"});
  cmd->callback([options]() { run(*options); });
}

}  // namespace gravitas::daemon::cli
