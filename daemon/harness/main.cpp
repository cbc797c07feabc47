// gravitas-harness: fault injection. `run FILE...` runs scenarios in process through the daemon's
// own cycle and diagnostics code and reports detection, delay, isolation and false alarms; `live
// FILE...` injects the same faults into a running gravitasd over DDS and scores its health topic.
#include <CLI/CLI.hpp>
#include <atomic>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "daemon/harness/harness_report.hpp"
#include "daemon/harness/harness_run.hpp"
#include "daemon/harness/live_run.hpp"
#include "daemon/harness/scenario_sampler.hpp"
#include "daemon/harness/signature_measurement.hpp"
#include "daemon/program/program.hpp"
#include "plant/device_loader.hpp"

namespace {
std::atomic<bool> stop_requested{false};
extern "C" void request_stop(int /*signo*/) { stop_requested.store(true); }

void print_report(const std::vector<gravitas::daemon::harness::ScenarioOutcome>& outcomes,
                  const std::string& format) {
  if (format == "json") {
    std::cout << gravitas::daemon::harness::report_json(outcomes).dump() << "\n";
  } else {
    std::cout << gravitas::daemon::harness::report_table(outcomes);
  }
}
}  // namespace

int main(int argc, char** argv) {
  using namespace gravitas::daemon::harness;
  CLI::App app{"gravitas-harness: fault injection and detection measurement"};
  app.require_subcommand(1);
  gravitas::daemon::program::add_version_flag(app, "gravitas-harness");
  CLI::App* run = app.add_subcommand("run", "run scenario files in process and report");
  std::vector<std::string> files;
  std::string format = "table";
  auto method = gravitas::estimator::Method::kDefault;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run->add_option("FILE", files, "scenario TOML files (docs/HARNESS.md)")->required();
  run->add_option("--format", format, "table or json")->check(CLI::IsMember({"table", "json"}));
  // Checked against the names, then parsed once here: the run sees estimator::Method.
  run->add_option_function<std::string>(
         "--method",
         [&method](const std::string& name) {
           method = *gravitas::estimator::method_from_string(name);
         },
         "calibration method: default or paper")
      ->check(CLI::IsMember({"default", "paper"}));
  run->add_option("--jobs", jobs, "scenarios run in parallel")->check(CLI::Range(1, 64));
  int seeds = 1;
  run->add_option("--seeds", seeds,
                  "runs of each scenario, with the file's seed, seed + 1, ... (detection rates "
                  "over seeded runs)")
      ->check(CLI::Range(1, 10000));
  CLI::App* sample = app.add_subcommand(
      "sample",
      "run a sampled scenario library in process (kinds, joints, onsets, profiles, magnitudes "
      "and units spread as docs/HARNESS.md describes) and report");
  SamplerSettings sampler;
  sample->add_option("--device", sampler.device, "embedded device or file");
  sample->add_option("--joints", sampler.joints, "1-based joints faults may strike (default all)")
      ->delimiter(',');
  sample->add_option("--count", sampler.count, "fault scenarios")->check(CLI::Range(0, 1000000));
  sample->add_option("--healthy", sampler.healthy_count, "fault-free scenarios")
      ->check(CLI::Range(0, 1000000));
  sample->add_option("--healthy-cycles", sampler.healthy_cycles, "cycles of each fault-free one")
      ->check(CLI::Range(1, 100000));
  sample->add_option("--seed", sampler.seed, "sampler seed (the units follow from it)");
  sample->add_option("--max-onset", sampler.max_onset_cycle, "onsets uniform over 0..N (0-based)")
      ->check(CLI::Range(0, 10000));
  sample
      ->add_option("--max-factor", sampler.max_factor,
                   "magnitudes up to this multiple of the documented minimum")
      ->check(CLI::Range(1.0, 1000.0));
  sample->add_option("--format", format, "table or json")->check(CLI::IsMember({"table", "json"}));
  sample->add_option("--jobs", jobs, "scenarios run in parallel")->check(CLI::Range(1, 64));
  CLI::App* live = app.add_subcommand(
      "live", "inject scenario faults into a running gravitasd (--test-mode) over DDS and report");
  std::vector<std::string> live_files;
  LiveOptions live_options;
  int cycle_timeout_s = 600;
  live->add_option("FILE", live_files, "scenario TOML files, run one after the other")->required();
  live->add_option("--domain", live_options.domain_id, "DDS domain of the daemon")
      ->check(CLI::Range(0, 232));
  live->add_option("--device", live_options.device_id, "device id (default: the only one)");
  live->add_option("--token", live_options.token, "the daemon's command token, if set");
  live->add_option("--cycle-timeout", cycle_timeout_s, "seconds to wait for one cycle's health")
      ->check(CLI::Range(1, 86400));
  live->add_option("--format", format, "table or json")->check(CLI::IsMember({"table", "json"}));
  CLI::App* sig = app.add_subcommand(
      "signatures",
      "measure a device model's cycle-to-cycle spreads and fault signatures on the simulated "
      "plant and write them as the C++ source diagnostics/measured_<model>.cpp");
  SignatureMeasurement measurement;
  std::string output;
  sig->add_option("--device", measurement.device, "embedded device or file");
  sig->add_option("--units", measurement.units, "healthy units drawn from the tolerances")
      ->check(CLI::Range(2, 10000));
  sig->add_option("--cycles-per-unit", measurement.cycles_per_unit, "healthy cycles per unit")
      ->check(CLI::Range(2, 10000));
  sig->add_option("--fault-units", measurement.fault_units,
                  "units given every fault at its documented minimum")
      ->check(CLI::Range(1, 10000));
  sig->add_option("--multiples", measurement.multiples,
                  "fault magnitudes as multiples of the documented minimum, one signature each")
      ->delimiter(',')
      ->check(CLI::Range(1.0, 100.0));
  sig->add_option("--seed", measurement.seed, "unit u is seeded SEED + u");
  sig->add_option("--output", output, "write the C++ source here (default: standard output)");
  sig->add_option("--jobs", jobs, "calibrations run in parallel")->check(CLI::Range(1, 64));
  if (const auto rejected = gravitas::daemon::program::reject_unknown_subcommand(
          app, "gravitas-harness", argc, argv)) {
    return *rejected;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return gravitas::daemon::program::exit_for(app, error);
  }
  try {
    if (sig->parsed()) {
      measurement.jobs = jobs;
      measurement.calibration =
          gravitas::estimator::options_for(gravitas::estimator::Method::kDefault);
      std::string command = "gravitas-harness signatures";
      for (int i = 2; i < argc; ++i) command += std::string(" ") + argv[i];
      const MeasuredTables tables = measure_signatures(measurement);
      std::string symbol = "kMeasured";
      bool upper = true;
      for (const char ch : tables.device) {
        if (ch == '-' || ch == '_') {
          upper = true;
        } else {
          symbol += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(ch))) : ch;
          upper = false;
        }
      }
      const std::string source = tables_as_cpp(tables, symbol, command);
      std::cerr << tables_summary(tables);
      if (output.empty()) {
        std::cout << source;
      } else {
        std::ofstream file(output, std::ios::trunc);
        file << source;
        if (!file.flush()) throw std::runtime_error("cannot write " + output);
      }
      return 0;
    }
    if (live->parsed()) {
      std::signal(SIGINT, request_stop);
      std::signal(SIGTERM, request_stop);
      live_options.cycle_timeout = std::chrono::seconds(cycle_timeout_s);
      std::vector<ScenarioOutcome> outcomes;
      for (const std::string& f : live_files) {
        outcomes.push_back(run_live(load_scenario(f), live_options, std::cerr, stop_requested));
        if (stop_requested) break;
      }
      print_report(outcomes, format);
      return stop_requested ? 130 : 0;
    }
    std::vector<Scenario> scenarios;
    if (sample->parsed()) {
      const int joints = gravitas::plant::load_device(sampler.device).description.joint_count();
      scenarios = sample_scenarios(sampler, joints);
    }
    for (const std::string& f : files) {
      const Scenario scenario = load_scenario(f);
      for (int k = 0; k < seeds; ++k) {
        scenarios.push_back(scenario);
        scenarios.back().seed += static_cast<std::uint64_t>(k);
      }
    }
    HarnessOptions options;
    options.calibration = gravitas::estimator::options_for(method);
    options.jobs = jobs;
    const auto outcomes = run_scenarios(scenarios, options);
    print_report(outcomes, format);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gravitas-harness: %s\n", e.what());
    return 1;
  }
}
