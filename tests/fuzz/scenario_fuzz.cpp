// libFuzzer target: harness scenario files (parse_scenario), then the per-fault arithmetic the
// harness runs on what was accepted (magnitude_at, minimum_reached_cycle,
// largest_plausible_magnitude). A rejected input must end in std::invalid_argument.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "daemon/harness/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace harness = gravitas::daemon::harness;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  harness::Scenario scenario;
  try {
    scenario = harness::parse_scenario(text, "fuzz.toml");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  for (const auto& fault : scenario.faults) {
    // First, onset and last cycles: where the step and ramp arithmetic changes.
    for (const int cycle : {0, fault.onset_cycle, scenario.cycles - 1}) {
      (void)harness::magnitude_at(fault, cycle);
    }
    (void)harness::minimum_reached_cycle(fault, scenario.cycles);
    (void)harness::largest_plausible_magnitude(fault.kind, fault.magnitude);
  }
  return 0;
}
