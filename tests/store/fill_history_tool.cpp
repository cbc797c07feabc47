// store_fill_history: writes seeded cycles into a history database, for trying the CLI by hand
// and for the CLI tests. Not installed.
#include <CLI/CLI.hpp>
#include <iostream>

#include "tests/store/history_fill.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Fill a gravitas history database with seeded test cycles"};
  std::string db;
  gravitas::test::FillSpec spec;
  int drift_joint = 0;
  int drift_from = 0;
  double drift_per_cycle = 0.0;
  double end_unix_s = 0.0;
  app.add_option("DB", db, "Database file")->required();
  app.add_option("--device-id", spec.device_id, "Device id (default: model name)");
  app.add_option("--cycles", spec.cycles, "Cycles to write")->check(CLI::PositiveNumber);
  app.add_option("--joints", spec.joints, "2 (two-link) or 6 (six-dof)")
      ->check(CLI::IsMember({2, 6}));
  app.add_option("--start", spec.first_start_unix_s, "Start of the first cycle, Unix seconds");
  app.add_option("--end", end_unix_s, "Start of the last cycle (overrides --start)");
  app.add_option("--step", spec.step_s, "Seconds between cycles");
  app.add_option("--seed", spec.seed, "Seed");
  app.add_option("--trace-points", spec.trace_points, "Trace points per cycle");
  app.add_option("--drift-joint", drift_joint, "Joint whose gain drifts");
  app.add_option("--drift-from", drift_from, "First drifting cycle (0-based)");
  app.add_option("--drift-per-cycle", drift_per_cycle, "Gain change per cycle, deg/V");
  app.add_flag("--faults", spec.faults, "Add fault events for the drift");
  CLI11_PARSE(app, argc, argv);
  if (end_unix_s > 0.0) {
    spec.first_start_unix_s = end_unix_s - spec.step_s * (spec.cycles - 1);
  }
  if (drift_joint > 0) {
    spec.drift = gravitas::test::GainDrift{drift_joint, drift_from, drift_per_cycle};
  }
  try {
    auto store = gravitas::daemon::store::HistoryWriter::open_writer(db);
    const auto last = gravitas::test::fill_history(store, spec);
    std::cout << last << '\n';
  } catch (const std::exception& error) {
    std::cerr << "store_fill_history: " << error.what() << '\n';
    return 1;
  }
  return 0;
}
