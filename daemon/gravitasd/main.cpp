// gravitasd: the gravitas daemon. Recalibrates the supervised devices on a schedule,
// stores every cycle, publishes health over DDS and runs under systemd as a Type=notify service.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "daemon/gravitasd/cycle_sink_factory.hpp"
#include "daemon/gravitasd/options.hpp"
#include "daemon/program/program.hpp"
#include "daemon/service/log.hpp"
#include "daemon/service/service.hpp"
#include "daemon/service/signals.hpp"

int main(int argc, char** argv) {
  using namespace gravitas::daemon;
  CLI::App app{
      "gravitasd: periodic self-calibration and health of tendon-driven "
      "hand-controllers, published over DDS"};
  program::add_version_flag(app, "gravitasd");
  DaemonOptions options;
  bool print_config = false;
  app.add_option("--config", options.config_file,
                 "TOML configuration file (default: " + service::default_config_path() +
                     " if it exists, else the embedded one, see --print-config)")
      ->check(CLI::ExistingFile);
  app.add_option("--db", options.db, "SQLite history database (overrides storage.path)");
  app.add_option("--domain", options.domain, "DDS domain id 0..232 (overrides dds.domain)");
  app.add_option("--interval", options.interval,
                 "time between cycles of a device: 0, 500ms, 30s, 10min, 1h (schedule.interval)");
  app.add_option("--cycles", options.cycles,
                 "run this many cycles per device, then exit 0 (0: until stopped)")
      ->check(CLI::Validator(
          [](const std::string& text) {
            return !text.empty() && text.find_first_not_of("0123456789") == std::string::npos
                       ? std::string()
                       : "must be a whole number >= 0 (0: run until stopped), not '" + text + "'";
          },
          "N >= 0"));
  app.add_option("--device", options.devices,
                 "supervise this device instead of the configured ones: MODEL, ID=MODEL or "
                 "ID=MODEL:SEED (repeatable)");
  app.add_flag("--test-mode", options.test_mode,
               "accept fault injection over the DDS command topic (tests and the harness only)");
  app.add_option("--runner", options.runner, "cycle runner: estimator or synthetic");
  app.add_option("--pace", options.pace,
                 "pacing of the 1 kHz loop: none or realtime (daemon.pace; a device's own "
                 "pace wins)");
  app.add_flag("-v,--verbose", options.verbose, "also log debug records");
  app.add_flag("--print-config", print_config,
               "print the configuration in effect (the --config file or the embedded default, "
               "with the flags applied) as TOML that --config reads back, and exit");
  bool print_default_config = false;
  app.add_flag("--print-default-config", print_default_config,
               "print the embedded default configuration, a comment on every key, and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return program::exit_for(app, error);
  }

  if (print_default_config) {
    std::cout << service::embedded_config();
    return 0;
  }

  try {
    if (print_config) {
      std::cout << service::to_toml(resolve_config(options));
      return 0;
    }
    // Before any thread exists, so every thread (Fast DDS's too) inherits the blocked signals.
    service::SignalFd signals;
    if (options.verbose) {
      service::set_log_threshold(service::Priority::kDebug);
    }
    auto config = resolve_config(options);
    service::ServiceHooks hooks;
    hooks.make_runner = make_cycle_runner;
    hooks.joint_count = device_joint_count;
    hooks.make_sink = make_cycle_sink;
    hooks.reload = [options] { return resolve_config(options); };
    service::Service daemon(std::move(config), std::move(hooks));
    return daemon.run(signals);
  } catch (const std::invalid_argument& e) {
    service::log(service::Priority::kError, std::string("gravitasd: ") + e.what());
    return 2;
  } catch (const std::exception& e) {
    service::log(service::Priority::kError, std::string("gravitasd: ") + e.what());
    return 1;
  }
}
