#include "daemon/harness/scenario_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace gravitas::daemon::harness {
namespace {

constexpr plant::FaultKind kKinds[] = {
    plant::FaultKind::kSensorGain,     plant::FaultKind::kSensorOffset,
    plant::FaultKind::kSensorNoise,    plant::FaultKind::kSensorStuck,
    plant::FaultKind::kTendonSlack,    plant::FaultKind::kTendonStiffness,
    plant::FaultKind::kTendonFriction, plant::FaultKind::kTendonBreak,
    plant::FaultKind::kMotorTorque,
};

/// Uniform integer in [low, high] from the engine's raw output (no library distribution, so the
/// library is the same on every C++ standard library).
int uniform_int(std::mt19937_64& rng, int low, int high) {
  const auto span = static_cast<std::uint64_t>(high - low + 1);
  return low + static_cast<int>(rng() % span);
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11U) * 0x1p-53; }

}  // namespace

std::vector<Scenario> sample_scenarios(const SamplerSettings& s, int joint_count) {
  std::vector<int> joints = s.joints;
  if (joints.empty()) {
    for (int j = 1; j <= joint_count; ++j) joints.push_back(j);
  }
  for (int j : joints) {
    if (j < 1 || j > joint_count) {
      throw std::invalid_argument("joint " + std::to_string(j) + " is not a joint of " + s.device +
                                  " (1.." + std::to_string(joint_count) + ")");
    }
  }
  if (s.max_onset_cycle < 0 || s.min_ramp_cycles < 1 || s.max_ramp_cycles < s.min_ramp_cycles ||
      !(s.max_factor >= 1.0) || s.tail_cycles < 1) {
    throw std::invalid_argument("sampler: onsets, ramp lengths, factor or tail out of range");
  }
  std::mt19937_64 rng(s.seed);
  std::vector<Scenario> out;
  constexpr std::uint64_t kUnitStride = 100003;
  const auto unit_seed = [&](int i) {
    return s.seed * kUnitStride + static_cast<std::uint64_t>(i);
  };
  for (int i = 0; i < s.count; ++i) {
    Scenario sc;
    sc.device = s.device;
    sc.seed = unit_seed(i);
    ScenarioFault f;
    f.kind = kKinds[static_cast<std::size_t>(
        uniform_int(rng, 0, static_cast<int>(std::size(kKinds)) - 1))];
    f.joint =
        joints[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(joints.size()) - 1))];
    f.onset_cycle = uniform_int(rng, 0, s.max_onset_cycle);
    int reach = f.onset_cycle;  // cycle at which the full magnitude is in effect
    if (const auto minimum = documented_minimum(f.kind)) {
      const double factor = std::exp(std::log(s.max_factor) * uniform01(rng));
      f.magnitude = largest_plausible_magnitude(f.kind, *minimum * factor);
      const bool signed_kind =
          f.kind == plant::FaultKind::kSensorGain || f.kind == plant::FaultKind::kSensorOffset;
      if (signed_kind && (rng() & 1U) != 0U) f.magnitude = -f.magnitude;
      if (uniform01(rng) < s.ramp_fraction) {
        f.profile = plant::FaultProfile::kRamp;
        f.ramp_cycles = uniform_int(rng, s.min_ramp_cycles, s.max_ramp_cycles);
        reach += f.ramp_cycles;
      }
    }
    sc.cycles = reach + 1 + s.tail_cycles;
    sc.faults.push_back(f);
    sc.file = "sampled-" + std::to_string(s.seed) + "-" + std::to_string(i) + " (" +
              std::string(plant::to_string(f.kind)) + "@" + std::to_string(f.joint) + ")";
    out.push_back(std::move(sc));
  }
  for (int i = 0; i < s.healthy_count; ++i) {
    Scenario sc;
    sc.device = s.device;
    sc.seed = unit_seed(s.count + i);
    sc.cycles = s.healthy_cycles;
    sc.file = "sampled-" + std::to_string(s.seed) + "-healthy-" + std::to_string(i);
    out.push_back(std::move(sc));
  }
  return out;
}

}  // namespace gravitas::daemon::harness
