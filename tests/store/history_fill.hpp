#pragma once
// Fills a history database with seeded cycles (tests, the benchmark and the fill tool), with an
// optional gain drift on one joint and the fault events a diagnostics layer would have opened.

#include <cstdint>
#include <optional>
#include <string>

#include "daemon/store/history_writer.hpp"

namespace gravitas::test {

struct GainDrift {
  int joint = 2;
  int from_cycle = 0;           ///< 0-based index of the first drifting cycle
  double gain_per_cycle = 0.0;  ///< deg/V added per cycle from there on
};

struct FillSpec {
  std::string device_id{};  ///< empty: the model name
  int cycles = 100;
  int joints = 2;  ///< 2 gives "two-link", otherwise "six-dof"
  double first_start_unix_s = 1.7e9;
  double step_s = 3600.0;
  std::uint64_t seed = 1;
  int trace_points = 0;
  int cycles_per_transaction = 500;
  std::optional<GainDrift> drift{};
  /// Open (and escalate) a sensor_gain fault on the drifting joint, plus one cleared event.
  bool faults = false;
};

/// Appends the cycles; returns the id of the last one.
daemon::store::CycleId fill_history(daemon::store::HistoryWriter& history, const FillSpec& spec);

}  // namespace gravitas::test
