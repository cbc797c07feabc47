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

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

plant::SimulatedHand faulted_hand(const plant::DeviceModel& device, std::uint64_t seed,
                                  const std::vector<plant::FaultSpec>& faults) {
  plant::SimulatedHand hand(device, seed);
  for (const plant::FaultSpec& fault : faults) {
    hand.inject(fault);
  }
  return hand;
}

}  // namespace

void in_scope(const HardwareScope& scope, plant::HardwareInterface& device,
              const std::function<void(plant::HardwareInterface&)>& body) {
  if (scope) {
    scope(device, body);
  } else {
    body(device);
  }
}

estimator::CalibrationResult calibrate_hardware(plant::HardwareInterface& hardware,
                                                std::uint64_t seed,
                                                const estimator::CalibrationOptions& options,
                                                const std::stop_token& stop,
                                                estimator::CalibrationObserver* observer) {
  const auto start = std::chrono::steady_clock::now();
  estimator::CalibrationResult result = estimator::calibrate(hardware, options, stop, observer);
  result.seed = seed;
  result.wall_time_s = seconds_since(start);
  return result;
}

estimator::CheckResult check_hardware(plant::HardwareInterface& hardware, std::uint64_t seed,
                                      const estimator::CalibrationOptions& options,
                                      const estimator::CalibrationResult& last,
                                      const estimator::CheckResult* reference,
                                      const std::stop_token& stop) {
  const auto start = std::chrono::steady_clock::now();
  const estimator::CalibrationModel model =
      estimator::make_calibration_model(hardware.description(), options);
  estimator::QuickCheckData data;
  estimator::CheckResult result =
      estimator::check(model, estimator::quick_check_options_for(hardware.description()), data,
                       hardware, last, reference, stop);
  result.seed = seed;
  result.wall_time_s = seconds_since(start);
  return result;
}

CalibrationWithReference calibrate_with_reference(plant::HardwareInterface& hardware,
                                                  std::uint64_t seed,
                                                  const estimator::CalibrationOptions& options,
                                                  const std::stop_token& stop,
                                                  estimator::CalibrationObserver* observer) {
  CalibrationWithReference out{calibrate_hardware(hardware, seed, options, stop, observer),
                               std::nullopt};
  if (out.result.interrupted || stop.stop_requested()) {
    return out;
  }
  // The reference belongs to the calibration: taken at once, on the device it calibrated.
  estimator::CheckResult reference =
      check_hardware(hardware, seed, options, out.result, nullptr, stop);
  if (reference.status == "ok") {
    out.reference = std::move(reference);
  }
  return out;
}

estimator::CalibrationResult run_simulated_cycle(const plant::DeviceModel& device,
                                                 std::uint64_t seed,
                                                 const std::vector<plant::FaultSpec>& faults,
                                                 const estimator::CalibrationOptions& options,
                                                 const std::stop_token& stop,
                                                 estimator::CalibrationObserver* observer) {
  plant::SimulatedHand hand = faulted_hand(device, seed, faults);
  return calibrate_hardware(hand, seed, options, stop, observer);
}

CalibrationWithReference run_simulated_calibration(const plant::DeviceModel& device,
                                                   std::uint64_t seed,
                                                   const std::vector<plant::FaultSpec>& faults,
                                                   const estimator::CalibrationOptions& options,
                                                   const std::stop_token& stop,
                                                   estimator::CalibrationObserver* observer,
                                                   const HardwareScope& scope) {
  plant::SimulatedHand hand = faulted_hand(device, seed, faults);
  CalibrationWithReference out;
  in_scope(scope, hand, [&](plant::HardwareInterface& hardware) {
    out = calibrate_with_reference(hardware, seed, options, stop, observer);
  });
  return out;
}

estimator::CheckResult run_simulated_check(const plant::DeviceModel& device, std::uint64_t seed,
                                           const std::vector<plant::FaultSpec>& faults,
                                           const estimator::CalibrationOptions& options,
                                           const estimator::CalibrationResult& last,
                                           const estimator::CheckResult& reference,
                                           const std::stop_token& stop,
                                           const HardwareScope& scope) {
  plant::SimulatedHand hand = faulted_hand(device, seed, faults);
  estimator::CheckResult result;
  in_scope(scope, hand, [&](plant::HardwareInterface& hardware) {
    result = check_hardware(hardware, seed, options, last, &reference, stop);
  });
  return result;
}

}  // namespace gravitas::daemon::cycle
