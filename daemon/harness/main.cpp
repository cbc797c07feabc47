// gravitas-harness: fault injection. `run FILE...` runs scenarios in process through the daemon's
// own cycle and diagnostics code and reports detection, delay, isolation and false alarms.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <thread>

#include "daemon/harness/harness_report.hpp"
#include "daemon/harness/harness_run.hpp"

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
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<Scenario> scenarios;
    for (const std::string& f : files) scenarios.push_back(load_scenario(f));
    HarnessOptions options;
    options.calibration = gravitas::estimator::options_for(
        *gravitas::estimator::method_from_string(method));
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
