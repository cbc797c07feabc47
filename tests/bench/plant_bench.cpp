// Cost of one 1 ms plant step (all substeps, sensors, ADC) and simulated seconds per wall second.
// Run: build/release/bin/plant_bench --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <string>

#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/transmission_map.hpp"

namespace {

void plant_step(benchmark::State& bench_state, const std::string& device) {
  using gravitas::plant::JointVector;
  gravitas::plant::SimulatedHand hand(gravitas::plant::load_device(device), 1);
  const int n = hand.joint_count();
  gravitas::plant::MotorCommand command;
  gravitas::plant::SensorReading reading;
  JointVector torque = JointVector::Zero(n);
  std::int64_t steps = 0;
  for (auto _ : bench_state) {
    // A slow torque wave keeps tendons, motors and links busy; values are not optimised away.
    const double phase = static_cast<double>(steps % 4000) / 4000.0;
    for (int j = 0; j < n; ++j) torque(j) = 0.05 * (phase < 0.5 ? 1.0 : -1.0);
    gravitas::plant::currents_for_torque(hand.description(), torque, command);
    hand.write(command);
    hand.read(reading);
    benchmark::DoNotOptimize(reading.position_v.data());
    ++steps;
  }
  const double sim_s = static_cast<double>(steps) * hand.period_s();
  bench_state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
}

void BM_PlantStepTwoLink(benchmark::State& s) { plant_step(s, "two-link"); }
void BM_PlantStepSixDof(benchmark::State& s) { plant_step(s, "six-dof"); }

}  // namespace

BENCHMARK(BM_PlantStepTwoLink);
BENCHMARK(BM_PlantStepSixDof);
BENCHMARK_MAIN();
