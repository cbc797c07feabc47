#include "daemon/harness/harness_run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <thread>

#include "daemon/cycle/simulated_cycle.hpp"
#include "diagnostics/monitor.hpp"
#include "plant/device_loader.hpp"
#include "plant/unit_variation.hpp"

namespace gravitas::daemon::harness {
namespace {

/// The hypothesis the device's verdict puts first: from the worst joint, most confident first.
void top_hypothesis(const diagnostics::DeviceHealth& h, FaultOutcome& out) {
  double best = -1.0;
  for (const auto& j : h.joints) {
    if (j.level != h.level) continue;
    for (const auto& hyp : j.hypotheses) {
      if (hyp.confidence > best) {
        best = hyp.confidence;
        out.isolated_kind = hyp.kind;
        out.isolated_joint = hyp.joint;
        out.isolated_confidence = hyp.confidence;
      }
    }
  }
}

}  // namespace

std::vector<plant::FaultSpec> faults_at(const Scenario& scenario, int c) {
  std::vector<plant::FaultSpec> active;
  for (const ScenarioFault& f : scenario.faults) {
    const auto m = magnitude_at(f, c);
    if (!m) continue;
    const bool healthy_value = plant::fault_takes_magnitude(f.kind) &&
                               *m == (f.kind == plant::FaultKind::kSensorNoise ? 1.0 : 0.0);
    if (!healthy_value) active.push_back(cycle::whole_cycle_fault(f.kind, f.joint - 1, *m));
  }
  return active;
}

plant::DeviceModel load_scenario_device(const Scenario& scenario) {
  plant::DeviceModel device;
  try {
    device = plant::load_device(scenario.device);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(scenario.file + ": key 'device': " + e.what());
  }
  const int n = device.description.joint_count();
  for (const ScenarioFault& f : scenario.faults) {
    if (f.joint > n) {
      throw std::invalid_argument(scenario.file + ": fault on joint " + std::to_string(f.joint) +
                                  " but " + scenario.device + " has " + std::to_string(n) +
                                  " joints");
    }
  }
  return device;
}

std::vector<FaultOutcome> fault_outcomes(const Scenario& scenario) {
  std::vector<FaultOutcome> out;
  for (const ScenarioFault& f : scenario.faults) {
    FaultOutcome fo;
    fo.fault = f;
    fo.minimum_cycle = minimum_reached_cycle(f, scenario.cycles);
    out.push_back(fo);
  }
  return out;
}

void record_cycle(ScenarioOutcome& out, int c, const diagnostics::DeviceHealth& health,
                  const std::vector<bool>& unobservable,
                  const std::vector<estimator::FailureCause>& causes,
                  std::vector<diagnostics::Level>& previous) {
  int first_onset = out.scenario.cycles;
  for (const ScenarioFault& f : out.scenario.faults) {
    first_onset = std::min(first_onset, f.onset_cycle);
  }
  previous.resize(health.joints.size(), diagnostics::Level::kOk);
  CycleLog log{c, health.level, health.message, {}};
  for (const auto& jh : health.joints) {
    if (jh.level == diagnostics::Level::kOk) continue;
    std::string evidence;
    for (const auto& e : jh.evidence) evidence += (evidence.empty() ? "" : ", ") + e.statistic;
    log.alarms.push_back("joint " + std::to_string(jh.joint) + " " +
                         std::string(diagnostics::to_string(jh.level)) + ": " + jh.message + " [" +
                         evidence + "]");
  }
  out.cycles.push_back(std::move(log));
  for (std::size_t j = 0; j < health.joints.size(); ++j) {
    const auto& jh = health.joints[j];
    if (c < first_onset) {
      if (j >= unobservable.size() || !unobservable[j]) ++out.healthy_joint_cycles;
      if (jh.level != diagnostics::Level::kOk && previous[j] == diagnostics::Level::kOk) {
        ++out.false_alarms;
      }
    }
    previous[j] = jh.level;
  }
  for (FaultOutcome& fo : out.faults) {
    if (fo.detected || c < fo.fault.onset_cycle || health.level == diagnostics::Level::kOk) {
      continue;
    }
    fo.detected = true;
    fo.detected_cycle = c;
    fo.delay_cycles = c - fo.fault.onset_cycle;
    fo.level = health.level;
    if (const auto u = static_cast<std::size_t>(fo.fault.joint - 1); u < causes.size()) {
      fo.self_test_cause = causes[u];
    }
    top_hypothesis(health, fo);
  }
}

ScenarioOutcome run_scenario(const Scenario& scenario, const HarnessOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // The scenario's seed is the unit: its manufacturing variation and its cycles' noise.
  const plant::DeviceModel device =
      plant::manufacture_unit(load_scenario_device(scenario), scenario.seed);
  const int n = device.description.joint_count();
  const diagnostics::DiagnosticsModel model =
      diagnostics::make_diagnostics_model(device.description.name, n);
  diagnostics::DiagnosticsData data;
  ScenarioOutcome out;
  out.scenario = scenario;
  out.faults = fault_outcomes(scenario);
  std::vector<diagnostics::Level> previous(static_cast<std::size_t>(n), diagnostics::Level::kOk);
  for (int c = 0; c < scenario.cycles; ++c) {
    const estimator::CalibrationResult result = cycle::run_simulated_cycle(
        device, cycle::cycle_seed(scenario.seed, c), faults_at(scenario, c), options.calibration);
    const diagnostics::DeviceHealth health =
        diagnostics::assess(model, data, scenario.device, result);
    std::vector<bool> unobservable;
    std::vector<estimator::FailureCause> causes;
    for (const auto& jr : result.joints) {
      unobservable.push_back(jr.status == estimator::JointStatus::kUnobservable);
      causes.push_back(jr.cause);
    }
    record_cycle(out, c, health, unobservable, causes, previous);
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::vector<ScenarioOutcome> run_scenarios(const std::vector<Scenario>& scenarios,
                                           const HarnessOptions& options) {
  std::vector<ScenarioOutcome> out(scenarios.size());
  // A worker thread must not let an exception escape; it is carried to the caller and rethrown.
  std::vector<std::exception_ptr> errors(scenarios.size());
  std::atomic<std::size_t> next{0};
  const auto worker = [&]() {
    for (std::size_t i = next++; i < scenarios.size(); i = next++) {
      try {
        out[i] = run_scenario(scenarios[i], options);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(scenarios.size())));
  for (int t = 0; t < jobs; ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return out;
}

}  // namespace gravitas::daemon::harness
