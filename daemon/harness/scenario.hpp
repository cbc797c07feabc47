#pragma once
// Fault-injection scenarios (TOML, documented in docs/HARNESS.md):
//
//   device = "two-link"      # embedded model name or device file
//   seed = 7
//   cycles = 40
//   [[fault]]
//   joint = 2                # 1-based
//   kind = "sensor_gain"     # plant fault names
//   onset_cycle = 25         # 0-based cycle from which the fault is present
//   profile = "ramp"         # "step" or "ramp"
//   magnitude = 0.01         # units per kind (docs/HARNESS.md)
//   ramp_cycles = 5          # ramps only: magnitude reached at onset_cycle + ramp_cycles

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "plant/fault.hpp"

namespace gravitas::daemon::harness {

struct ScenarioFault {
  int joint = 1;  ///< 1-based
  plant::FaultKind kind = plant::FaultKind::kSensorGain;
  int onset_cycle = 0;
  plant::FaultProfile profile = plant::FaultProfile::kStep;
  double magnitude = 0.0;
  int ramp_cycles = 0;
};

struct Scenario {
  std::string file;  ///< where it came from (error messages, reports)
  std::string device = "two-link";
  std::uint64_t seed = 0;
  int cycles = 0;
  std::vector<ScenarioFault> faults;
};

/// Parses scenario TOML; throws std::invalid_argument naming the source, key and problem.
[[nodiscard]] Scenario parse_scenario(std::string_view toml_text, std::string_view source);
/// Reads and parses a scenario file.
[[nodiscard]] Scenario load_scenario(const std::string& path);

/// Magnitude of `fault` in effect during `cycle`, or nullopt when it is not (yet) present.
[[nodiscard]] std::optional<double> magnitude_at(const ScenarioFault& fault, int cycle);

/// The documented minimum detectable magnitude of a kind (docs/HARNESS.md), in the
/// scenario's magnitude unit; nullopt for the kinds that take none (stuck sensor, broken tendon).
[[nodiscard]] std::optional<double> documented_minimum(plant::FaultKind kind);

/// `magnitude` of `kind` within what the kind can be: a fraction lost (tendon stiffness, motor
/// torque) stays at most 0.9, since all of it is a broken tendon or a dead motor; other kinds
/// are returned as they are.
[[nodiscard]] double largest_plausible_magnitude(plant::FaultKind kind, double magnitude);

/// First cycle in which `fault` is at or above its documented minimum: the onset for kinds
/// without a magnitude; nullopt when it never gets there within `cycles`.
[[nodiscard]] std::optional<int> minimum_reached_cycle(const ScenarioFault& fault, int cycles);

}  // namespace gravitas::daemon::harness
