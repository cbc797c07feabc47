#pragma once
// A sampled scenario library: the field's spread of faults instead of a hand-written list. Each
// scenario is one unit (its seed) with one fault of a kind drawn uniformly from the documented
// kinds, on a joint drawn from the given ones, with its onset uniform over the first cycles of
// the unit's life, a step or a ramp, and a magnitude log-uniform between the kind's documented
// minimum and `max_factor` times it (sign drawn for gain and offset; a fraction of stiffness or
// torque lost at most 0.9). A run stops a few cycles
// after the fault has reached its minimum: long enough to score detection and isolation, no
// longer, so thousands of scenarios run in an hour.

#include <cstdint>
#include <string>
#include <vector>

#include "daemon/harness/scenario.hpp"

namespace gravitas::daemon::harness {

struct SamplerSettings {
  std::string device = "two-link";
  std::vector<int> joints;  ///< 1-based joints faults may strike (empty: all of the device's)
  int count = 100;          ///< fault scenarios
  int healthy_count = 0;    ///< fault-free scenarios, of healthy_cycles each
  int healthy_cycles = 60;
  std::uint64_t seed = 1;      ///< sampler seed; scenario i is unit seed * 100003 + i
  int max_onset_cycle = 29;    ///< onsets uniform over 0..max (0-based cycles)
  double ramp_fraction = 0.3;  ///< share of ramps among the kinds that take a magnitude
  int min_ramp_cycles = 3, max_ramp_cycles = 10;
  double max_factor = 3.0;  ///< magnitudes up to this multiple of the documented minimum
  int tail_cycles = 4;      ///< cycles run after the fault reaches its minimum
};

/// The sampled scenarios, deterministic in the settings. `joint_count` is the device's.
/// Throws std::invalid_argument for settings that cannot be met (a joint beyond joint_count).
[[nodiscard]] std::vector<Scenario> sample_scenarios(const SamplerSettings& settings,
                                                     int joint_count);

}  // namespace gravitas::daemon::harness
