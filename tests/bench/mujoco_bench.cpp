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
// difference between its default integration (six-dof: 4 low-dissipation RK steps per sample)
// and classical RK4 at 64 steps per sample. MuJoCo's error at k steps per sample (timestep
// 1 ms / k) is the same difference against MuJoCo's own reference, RK4 at 128 steps per sample.
// Slack events make the error at a given k partly a matter of where the steps fall (RK4's is
// not monotonic in k here), so for each integrator (RK4 on k up to 64, semi-implicit Euler up to
// 256) the chosen k is the smallest of the ladder 1, 2, 3, 4, 6, 8, 12, 16, 24, ... at which it
// and every larger rung have an error at most the plant's. MuJoCo's implicit integrator is left
// out: first order like Euler, with a costlier step. The calibration prints every figure to
// stderr and takes about a minute.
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

#include "mujoco_model.hpp"
#include "plant/device_loader.hpp"
#include "plant/simulated_hand.hpp"
#include "plant/transmission_map.hpp"
#include "test_support.hpp"

namespace {

using namespace gravitas::plant;  // NOLINT(google-build-using-namespace): a benchmark file

constexpr int kScenarioSamples = 3000;
constexpr int kReferenceSteps = 128;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

/// The IntegrationAccuracy scenario's controller: gravity compensation plus PD tracking of a
/// sine about the start pose (wrist motions small enough that their tendons stay taut).
class Tracker {
 public:
  Tracker(const DeviceModel& m, const JointVector& start)
      : model_(m), chain_(test::chain_of(m)), start_(start) {}

  void command(std::int64_t sample, const JointVector& theta, const JointVector& theta_dot,
               MotorCommand& out) const {
    const int n = chain_.joint_count;
    const JointVector g = test::gravity_torque(chain_, theta);
    JointVector tau(n);
    const double phase =
        std::sin(2.0 * std::numbers::pi * 0.7 * static_cast<double>(sample) * 1e-3);
    for (int j = 0; j < n; ++j) {
      const double amplitude = j >= 3 ? 0.1 : 0.4;
      const double kp = j >= 3 ? 0.2 : 2.0;
      tau(j) = g(j) + kp * (start_(j) + amplitude * phase - theta(j)) - 0.025 * kp * theta_dot(j);
    }
    currents_for_torque(model_.description, test::to_drive_torque(model_, tau), out);
  }

 private:
  const DeviceModel& model_;
  ChainModel chain_;
  JointVector start_;
};

/// MuJoCo's model of the device driven like the plant: write() holds the currents for one
/// sample of k MuJoCo steps.
class MujocoHand {
 public:
  MujocoHand(const DeviceModel& m, std::string_view integrator, int steps_per_sample)
      : model_(test::compile_mjcf(
            test::drive_mjcf(m, {m.description.period_s / steps_per_sample, integrator}))),
        data_(mj_makeData(model_.get())),
        steps_(steps_per_sample),
        n_(m.description.joint_count()) {
    const SimulatedHand start(m, 1);  // the plant's initial state, motors included
    const PlantState& s = start.state();
    for (int j = 0; j < n_; ++j) {
      const auto i = static_cast<std::size_t>(j);
      const std::string id = std::to_string(j);
      theta_[i] = index(mjOBJ_JOINT, "theta" + id);
      motor_a_[i] = index(mjOBJ_JOINT, "motor_a" + id);
      motor_b_[i] = index(mjOBJ_JOINT, "motor_b" + id);
      current_a_[i] = index(mjOBJ_ACTUATOR, "current_a" + id);
      current_b_[i] = index(mjOBJ_ACTUATOR, "current_b" + id);
      limit_a_[i] = m.joints[i].motor.current_limit_a;
      const double offset = m.description.joints[i].transmission.pretension_n /
                            (m.joints[i].tendon.stiffness_n_per_m *
                             m.description.joints[i].transmission.motor_capstan_radius_m);
      data_->qpos[model_->jnt_qposadr[theta_[i]]] = s.theta_rad(j);
      data_->qpos[model_->jnt_qposadr[motor_a_[i]]] = s.motor_a_rad(j) + offset;
      data_->qpos[model_->jnt_qposadr[motor_b_[i]]] = s.motor_b_rad(j) + offset;
    }
    mj_forward(model_.get(), data_.get());
  }

  void write(const MotorCommand& c) {
    for (int j = 0; j < n_; ++j) {
      const auto i = static_cast<std::size_t>(j);
      data_->ctrl[current_a_[i]] = std::clamp(c.current_a_amp(j), -limit_a_[i], limit_a_[i]);
      data_->ctrl[current_b_[i]] = std::clamp(c.current_b_amp(j), -limit_a_[i], limit_a_[i]);
    }
    for (int k = 0; k < steps_; ++k) mj_step(model_.get(), data_.get());
  }

  [[nodiscard]] double theta(int j) const {
    return data_->qpos[model_->jnt_qposadr[theta_[static_cast<std::size_t>(j)]]];
  }
  [[nodiscard]] double theta_dot(int j) const {
    return data_->qvel[model_->jnt_dofadr[theta_[static_cast<std::size_t>(j)]]];
  }
  /// MuJoCo found the state unstable (it then resets the state).
  [[nodiscard]] bool unstable() const { return data_->warning[mjWARN_BADQACC].number > 0; }

 private:
  int index(mjtObj type, const std::string& name) const {
    return mj_name2id(model_.get(), type, name.c_str());
  }

  test::MjModelPtr model_;
  test::MjDataPtr data_;
  int steps_ = 1;
  int n_ = 0;
  std::array<int, kMaxJoints> theta_{}, motor_a_{}, motor_b_{}, current_a_{}, current_b_{};
  std::array<double, kMaxJoints> limit_a_{};
};

/// Joint angles of the scenario, sample after sample (n per sample), with what the MuJoCo
/// model's validity needs from the plant's run.
struct Trajectory {
  std::vector<double> theta_rad;
  double min_tension_n = 1e300;
  bool inside_limits = true;
  bool unstable = false;
};

Trajectory plant_trajectory(const DeviceModel& m) {
  SimulatedHand hand(m, 1);
  const int n = hand.joint_count();
  const Tracker tracker(m, hand.state().theta_rad);
  MotorCommand command;
  Trajectory out;
  for (int k = 0; k < kScenarioSamples; ++k) {
    tracker.command(k, hand.state().theta_rad, hand.state().theta_dot_rad_per_s, command);
    hand.write(command);
    const PlantState& s = hand.state();
    for (int j = 0; j < n; ++j) {
      out.theta_rad.push_back(s.theta_rad(j));
      out.min_tension_n = std::min({out.min_tension_n, s.tension_a_n(j), s.tension_b_n(j)});
      const auto i = static_cast<std::size_t>(j);
      const double a = (m.joints[i].sensor.gain_deg_per_v * m.description.joints[i].limit_min_v +
                        m.joints[i].sensor.offset_deg) /
                       kDegPerRad;
      const double b = (m.joints[i].sensor.gain_deg_per_v * m.description.joints[i].limit_max_v +
                        m.joints[i].sensor.offset_deg) /
                       kDegPerRad;
      out.inside_limits =
          out.inside_limits && s.theta_rad(j) >= std::min(a, b) && s.theta_rad(j) <= std::max(a, b);
    }
  }
  return out;
}

Trajectory mujoco_trajectory(const DeviceModel& m, std::string_view integrator, int steps) {
  MujocoHand hand(m, integrator, steps);
  const int n = m.description.joint_count();
  const Tracker tracker(m, SimulatedHand(m, 1).state().theta_rad);
  MotorCommand command;
  JointVector theta(n), theta_dot(n);
  Trajectory out;
  for (int k = 0; k < kScenarioSamples && !out.unstable; ++k) {
    for (int j = 0; j < n; ++j) {
      theta(j) = hand.theta(j);
      theta_dot(j) = hand.theta_dot(j);
    }
    tracker.command(k, theta, theta_dot, command);
    hand.write(command);
    for (int j = 0; j < n; ++j) out.theta_rad.push_back(hand.theta(j));
    out.unstable = hand.unstable();
  }
  return out;
}

/// Worst joint-angle difference, degrees (infinite if either run went unstable).
double worst_deg(const Trajectory& a, const Trajectory& b) {
  if (a.unstable || b.unstable || a.theta_rad.size() != b.theta_rad.size()) return INFINITY;
  double worst = 0.0;
  for (std::size_t i = 0; i < a.theta_rad.size(); ++i) {
    const double d = std::abs(a.theta_rad[i] - b.theta_rad[i]);
    worst = std::isfinite(d) ? std::max(worst, d) : INFINITY;
  }
  return worst * kDegPerRad;
}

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
  const Trajectory plant = plant_trajectory(m);
  const Trajectory plant_reference = plant_trajectory(fine);
  out.plant_error_deg = worst_deg(plant, plant_reference);
  const Trajectory reference = mujoco_trajectory(m, "RK4", kReferenceSteps);
  // The same method at the same step on both sides: what is left is the models' difference.
  const Trajectory same_step = mujoco_trajectory(m, "RK4", fine.substeps);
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
  for (const auto& [integrator, largest] : {std::pair{"RK4", 64}, std::pair{"Euler", 256}}) {
    Calibrated c{integrator, 0, INFINITY};
    for (const int k : ladder) {
      if (k > largest) break;
      const double e = worst_deg(mujoco_trajectory(m, integrator, k), reference);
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
  MujocoHand mujoco(m, c.integrator, c.steps_per_sample);
  const int n = m.description.joint_count();
  const Tracker tracker(m, plant.state().theta_rad);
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
