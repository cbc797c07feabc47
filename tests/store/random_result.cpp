#include "tests/store/random_result.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace gravitas::test {

estimator::CalibrationResult random_result(std::uint64_t seed, int joints, int trace_points) {
  using estimator::JointStatus;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_int_distribution<int> eighth(0, 7);
  std::uniform_int_distribution<int> bad_status(1, 4);

  estimator::CalibrationResult result;
  result.device = joints == 2 ? "two-link" : "six-dof";
  result.seed = seed;
  result.method = seed % 2 == 0 ? "default" : "paper";
  result.sim_time_s = 60.0 + 5.0 * std::abs(noise(rng));
  result.wall_time_s = 0.04 + 0.001 * std::abs(noise(rng));
  bool all_ok = true;
  for (int j = 1; j <= joints; ++j) {
    estimator::JointResult joint;
    joint.joint = j;
    joint.true_gain_deg_per_v = -7.6 - 0.3 * j;
    joint.true_offset_deg = -17.5 + 11.0 * j;
    if (eighth(rng) == 0) {
      joint.status = static_cast<JointStatus>(bad_status(rng));
      joint.reason = "seeded failure " + std::to_string(seed) + "/" + std::to_string(j);
      joint.cause = estimator::kAllFailureCauses[static_cast<std::size_t>(
          1 +
          (seed + static_cast<std::uint64_t>(j)) % (std::size(estimator::kAllFailureCauses) - 1))];
      joint.torque_residual_rms_n_m = 0.1 * std::abs(noise(rng));
      all_ok = false;
    } else {
      joint.status = JointStatus::kConverged;
      joint.gain_deg_per_v = joint.true_gain_deg_per_v * (1.0 + 1e-3 * noise(rng));
      joint.offset_deg = joint.true_offset_deg + 0.05 * noise(rng);
      const double gain_half = 0.01 + 0.002 * std::abs(noise(rng));
      const double offset_half = 0.05 + 0.01 * std::abs(noise(rng));
      joint.gain_ci95_deg_per_v = {joint.gain_deg_per_v - gain_half,
                                   joint.gain_deg_per_v + gain_half};
      joint.offset_ci95_deg = {joint.offset_deg - offset_half, joint.offset_deg + offset_half};
      joint.converged_after_s = 8.0 + std::abs(noise(rng));
      joint.gravity_moment_n_m = 0.2 + 0.01 * noise(rng);
      joint.inertia_kg_m2 = 1e-3 * (1.0 + 0.01 * noise(rng));
      joint.coulomb_friction_n_m = 0.01 * (1.0 + 0.05 * noise(rng));
      joint.viscous_friction_n_m_s_per_rad = 1e-4 * (1.0 + 0.05 * noise(rng));
      joint.polynomial = {0.1 * noise(rng), 0.2 + 0.01 * noise(rng), -0.05 + 0.01 * noise(rng)};
      joint.torque_residual_rms_n_m = 1e-3 * (1.0 + 0.1 * std::abs(noise(rng)));
      joint.max_current_fraction = 0.5 + 0.1 * std::abs(noise(rng));
      joint.reversal_distortion = 0.03 * (1.0 + 0.1 * std::abs(noise(rng)));
    }
    result.joints.push_back(joint);
  }
  result.status = all_ok ? "ok" : "failed";
  // The trace walks through the phases in order (friction and gain per joint, then the offsets),
  // each series converging exponentially from zero like an adaptive estimate.
  std::vector<std::pair<std::string, int>> series;
  for (int j = 1; j <= joints; ++j) {
    series.emplace_back("friction", j);
  }
  for (int j = 1; j <= joints; ++j) {
    series.emplace_back("gain", j);
  }
  series.emplace_back("offset", 0);
  const int per_series = std::max(1, trace_points / static_cast<int>(series.size()));
  std::vector<double> targets(4);
  for (int i = 0; i < trace_points; ++i) {
    const auto s = std::min(series.size() - 1, static_cast<std::size_t>(i / per_series));
    const int k = i - static_cast<int>(s) * per_series;
    if (k == 0) {
      for (auto& target : targets) {
        target = noise(rng);
      }
    }
    estimator::TracePoint point;
    point.time_s = 0.01 * i;
    point.phase = series[s].first;
    point.joint = series[s].second;
    const double settle = std::exp(-0.05 * k);
    for (const double target : targets) {
      point.parameters.push_back(target * (1.0 - settle) + 0.3 * settle * noise(rng));
    }
    result.trace.push_back(point);
  }
  // Gravity terms from a stream of their own, so the values above stay what they were.
  std::mt19937_64 gravity_rng(seed ^ 0x5851F42D4C957F2DULL);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int j = 1; j <= joints && all_ok; ++j) {
    estimator::GravityTerm term;
    term.joint = j;
    const double x = unit(gravity_rng), y = unit(gravity_rng), z = unit(gravity_rng);
    const double norm = std::sqrt(x * x + y * y + z * z);
    term.direction = {x / norm, y / norm, z / norm};
    term.first_moment_kg_m = 0.01 * (1.0 + 0.1 * unit(gravity_rng));
    result.gravity_model.push_back(term);
  }
  return result;
}

daemon::store::CycleRecord random_cycle_record(std::uint64_t seed, int joints, int trace_points) {
  daemon::store::CycleRecord record;
  record.result = random_result(seed, joints, trace_points);
  record.started_unix_s = 1.7e9 + static_cast<double>(seed);
  record.ended_unix_s = record.started_unix_s + 60.0;
  record.settings = {{"seed", seed}};
  return record;
}

}  // namespace gravitas::test
