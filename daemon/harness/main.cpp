// gravitas-harness: fault injection. `run FILE...` runs scenarios in process through the daemon's
// own cycle and diagnostics code and reports detection, delay, isolation and false alarms.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <thread>

#include "daemon/harness/harness_report.hpp"
#include "daemon/harness/harness_run.hpp"
#include "daemon/harness/signature_measurement.hpp"

int main(int argc, char** argv) {
  using namespace gravitas::daemon::harness;
  CLI::App app{"gravitas-harness: fault injection and detection measurement"};
  app.require_subcommand(1);
  CLI::App* run = app.add_subcommand("run", "run scenario files in process and report");
  std::vector<std::string> files;
  std::string format = "table";
  std::string method = "default";
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run->add_option("FILE", files, "scenario TOML files (docs/HARNESS.md)")->required();
  run->add_option("--format", format, "table or json")->check(CLI::IsMember({"table", "json"}));
  run->add_option("--method", method, "calibration method: default or paper")
      ->check(CLI::IsMember({"default", "paper"}));
  run->add_option("--jobs", jobs, "scenarios run in parallel")->check(CLI::Range(1, 64));
  CLI::App* sig = app.add_subcommand(
      "signatures", "measure fault signatures on the simulated plant and print them as C++");
  SignatureMeasurement measurement;
  sig->add_option("--device", measurement.device, "embedded device or file");
  sig->add_option("--healthy-seeds", measurement.healthy_seeds)->check(CLI::Range(3, 1000));
  sig->add_option("--fault-seeds", measurement.fault_seeds)->check(CLI::Range(1, 1000));
  sig->add_option("--seed", measurement.seed);
  sig->add_option("--jobs", jobs, "calibrations run in parallel")->check(CLI::Range(1, 64));
  CLI11_PARSE(app, argc, argv);
  try {
    if (sig->parsed()) {
      measurement.jobs = jobs;
      measurement.calibration =
          gravitas::estimator::options_for(gravitas::estimator::Method::kDefault);
      std::string command = "gravitas-harness signatures";
      for (int i = 2; i < argc; ++i) command += std::string(" ") + argv[i];
      std::cout << signatures_as_cpp(measurement.device, measure_signatures(measurement), command);
      return 0;
    }
    std::vector<Scenario> scenarios;
    for (const std::string& f : files) scenarios.push_back(load_scenario(f));
    HarnessOptions options;
    options.calibration =
        gravitas::estimator::options_for(*gravitas::estimator::method_from_string(method));
    options.jobs = jobs;
    const auto outcomes = run_scenarios(scenarios, options);
    if (format == "json") {
      std::cout << report_json(outcomes).dump(2) << "\n";
    } else {
      std::cout << report_table(outcomes);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gravitas-harness: %s\n", e.what());
    return 1;
  }
}
