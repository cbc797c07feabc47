#include "daemon/cycle/simulated_cycle.hpp"

#include <chrono>

#include "plant/simulated_hand.hpp"

namespace gravitas::daemon::cycle {

std::uint64_t cycle_seed(std::uint64_t device_seed, std::int64_t cycle) {
  // SplitMix64 of the pair: neighbouring cycles and devices get unrelated noise streams.
  std::uint64_t z = device_seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(cycle) + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

estimator::CalibrationResult run_simulated_cycle(const plant::DeviceModel& device,
                                                 std::uint64_t seed,
                                                 const std::vector<plant::FaultSpec>& faults,
                                                 const estimator::CalibrationOptions& options,
                                                 const std::stop_token& stop) {
  const auto start = std::chrono::steady_clock::now();
  plant::SimulatedHand hand(device, seed);
  for (const plant::FaultSpec& fault : faults) {
    hand.inject(fault);
  }
  estimator::CalibrationResult result = estimator::calibrate(hand, options, stop);
  result.seed = seed;
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace gravitas::daemon::cycle
