// Cost of simulating six-dof with the plant (SimulatedHand: one write() and read() per 1 ms
// sample) against MuJoCo 2.2.2 on the same device at the same accuracy, in one run.
//
// The MuJoCo model (tests/plant/mujoco_model.hpp, drive_mjcf) is the chain with its drive: the
// links, two rotor hinges per joint (rotor inertia, motor viscous friction as joint damping),
// two fixed tendons per joint coupling each rotor to its joint through capstan and drum radii,
// the joint's viscous friction as joint damping, the motor currents as actuator controls
// (clipped to the current limit like the plant's), and an mjcb_passive callback for the laws
// MuJoCo has no element for: tendons that pull only while stretched (max(0, k s + c s_dot)) and
// the smooth Coulomb friction of joints and rotors. End stops are absent; the calibration checks
// that the plant's reference run stays inside the limits. Integrated by MuJoCo's RK4 at the
// plant's reference step, the model follows the plant's reference run to 5e-12 degree.
//
// Same accuracy. The scenario is the plant's IntegrationAccuracy test: 3 s of gravity-
// compensated PD tracking of a 0.7 Hz sine, the controller closed once per 1 ms sample on each
// simulator's own state; tendons go slack in it. The plant's error is its worst joint-angle
// difference between its default integration (the device file's low-dissipation substeps)
// and classical RK4 at 64 steps per sample. MuJoCo's error at k steps per sample (timestep
// 1 ms / k) is the same difference against MuJoCo's own reference, RK4 at 128 steps per sample.
// Slack events make the error at a given k partly a matter of where the steps fall (RK4's is
// not monotonic in k here), so for each integrator (RK4 on k up to 64, semi-implicit Euler and
// implicit up to 256) the chosen k is the smallest of the ladder 1, 2, 3, 4, 6, 8, 12, 16, 24,
// ... at which it and every larger rung have an error at most the plant's. The calibration
// prints every figure to stderr and takes a few minutes (the implicit integrator's most).
//
// Run: build/release/bin/mujoco_bench --benchmark_repetitions=3
//        --benchmark_report_aggregates_only=true
// Each benchmark alternates one sample of the plant with one sample of MuJoCo at the calibrated
// k, timing only the simulators (not the controller), and reports ns per 1 ms of device time
// for each (plant_ns_per_ms, mujoco_ns_per_ms), their ratio (mujoco_over_plant), k and both
// errors. Alternating keeps the ratio steady on a shared machine while the absolute times move.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "mujoco_drive.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/transmission_map.hpp"
#include "test_support.hpp"

namespace {

using namespace gravitas::plant;  // NOLINT(google-build-using-namespace): a benchmark file

using test::mujoco_trajectory;
using test::MujocoDrive;
using test::plant_trajectory;
using test::TrackingController;
using test::Trajectory;
using test::worst_deg;

constexpr int kScenarioSamples = 3000;
constexpr int kReferenceSteps = 128;

/// One MuJoCo integrator at the calibrated steps per sample.
struct Calibrated {
  std::string integrator;
  int steps_per_sample = 0;  ///< 0: no k up to the search limit reached the plant's accuracy
  double error_deg = 0.0;
};

struct Calibration {
  double plant_error_deg = 0.0;
  std::vector<Calibrated> mujoco;
};

Calibration calibrate(const DeviceModel& m) {
  Calibration out;
  DeviceModel fine = m;
  fine.integrator = Integrator::kClassicRk4;
  fine.substeps = 64;
  const Trajectory plant = plant_trajectory(m, kScenarioSamples);
  const Trajectory plant_reference = plant_trajectory(fine, kScenarioSamples);
  out.plant_error_deg = worst_deg(plant, plant_reference);
  const Trajectory reference = mujoco_trajectory(m, "RK4", kReferenceSteps, kScenarioSamples);
  // The same method at the same step on both sides: what is left is the models' difference.
  const Trajectory same_step = mujoco_trajectory(m, "RK4", fine.substeps, kScenarioSamples);
  std::fprintf(stderr,
               "six-dof, %d samples: plant (%d steps/sample) against its reference (RK4, 64): "
               "%.3g deg\n  plant reference: min tendon tension %.3g N, joints inside limits: "
               "%s\n  MuJoCo RK4 at 64 steps/sample against plant reference: %.3g deg\n"
               "  MuJoCo reference (RK4, %d steps/sample) against plant reference: %.3g deg\n",
               kScenarioSamples, m.substeps, out.plant_error_deg, plant_reference.min_tension_n,
               plant_reference.inside_limits ? "yes" : "NO", worst_deg(same_step, plant_reference),
               kReferenceSteps, worst_deg(reference, plant_reference));
  // Slack events make the error of any step count partly a matter of where the steps fall
  // (RK4's is not monotonic in k here), so k must hold from itself up to the ladder's end.
  const std::vector<int> ladder = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256};
  for (const auto& [integrator, largest] :
       {std::pair{"RK4", 64}, std::pair{"Euler", 256}, std::pair{"implicit", 256}}) {
    Calibrated c{integrator, 0, INFINITY};
    for (const int k : ladder) {
      if (k > largest) break;
      const double e = worst_deg(mujoco_trajectory(m, integrator, k, kScenarioSamples), reference);
      std::fprintf(stderr, "  MuJoCo %s, %d steps/sample: %.3g deg\n", integrator, k, e);
      if (e > out.plant_error_deg) {
        c = {integrator, 0, INFINITY};
      } else if (c.steps_per_sample == 0) {
        c = {integrator, k, e};
      }
    }
    std::fprintf(stderr, "  -> MuJoCo %s: %d steps per sample (error %.3g deg)\n", integrator,
                 c.steps_per_sample, c.error_deg);
    out.mujoco.push_back(c);
  }
  return out;
}

void plant_against_mujoco(benchmark::State& bench, const DeviceModel& m, const Calibrated& c,
                          double plant_error_deg) {
  SimulatedHand plant(m, 1);
  MujocoDrive mujoco(m, c.integrator, c.steps_per_sample);
  const int n = m.description.joint_count();
  const TrackingController tracker(m, plant.state().theta_rad);
  MotorCommand command;
  SensorReading reading;
  JointVector theta(n), theta_dot(n);
  std::int64_t sample = 0;
  std::chrono::nanoseconds plant_ns{0}, mujoco_ns{0};
  using Clock = std::chrono::steady_clock;
  for (auto _ : bench) {
    tracker.command(sample, plant.state().theta_rad, plant.state().theta_dot_rad_per_s, command);
    const auto t0 = Clock::now();
    plant.write(command);
    plant.read(reading);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(reading.position_v.data());
    for (int j = 0; j < n; ++j) {
      theta(j) = mujoco.theta(j);
      theta_dot(j) = mujoco.theta_dot(j);
    }
    tracker.command(sample, theta, theta_dot, command);
    const auto t2 = Clock::now();
    mujoco.write(command);
    const auto t3 = Clock::now();
    plant_ns += t1 - t0;
    mujoco_ns += t3 - t2;
    ++sample;
  }
  if (mujoco.unstable()) bench.SkipWithError("MuJoCo went unstable");
  const double samples = static_cast<double>(std::max<std::int64_t>(sample, 1));
  const double p = static_cast<double>(plant_ns.count()) / samples;
  const double q = static_cast<double>(mujoco_ns.count()) / samples;
  bench.counters["plant_ns_per_ms"] = p;
  bench.counters["mujoco_ns_per_ms"] = q;
  bench.counters["mujoco_over_plant"] = q / p;
  bench.counters["mujoco_steps_per_ms"] = c.steps_per_sample;
  bench.counters["plant_error_deg"] = plant_error_deg;
  bench.counters["mujoco_error_deg"] = c.error_deg;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  mjcb_passive = test::add_plant_passive_forces;
  static const DeviceModel model = load_device("six-dof");

  static const Calibration calibration = calibrate(model);
  for (const Calibrated& c : calibration.mujoco) {
    if (c.steps_per_sample == 0) continue;
    benchmark::RegisterBenchmark(("SixDof/PlantAgainstMujoco" + c.integrator).c_str(),
                                 [&c](benchmark::State& s) {
                                   plant_against_mujoco(s, model, c, calibration.plant_error_deg);
                                 });
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
