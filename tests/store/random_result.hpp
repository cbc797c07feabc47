#pragma once
// Seeded, plausible calibration results for store and report tests. The estimator is written in
// parallel; a store only needs values of the right shape, including the awkward ones (NaN,
// every status, empty and long traces).

#include <cstdint>

#include "daemon/store/records.hpp"
#include "estimator/calibration_result.hpp"

namespace gravitas::test {

/// Deterministic in (seed, joints, trace_points). About one joint in eight is not converged and
/// carries NaN fields and a reason.
[[nodiscard]] estimator::CalibrationResult random_result(std::uint64_t seed, int joints,
                                                         int trace_points);

/// A cycle of random_result(seed, joints, trace_points) starting at 1.7e9 + seed s (Unix
/// time), 60 s long, with settings {"seed": seed}; device_id is left empty.
[[nodiscard]] daemon::store::CycleRecord random_cycle_record(std::uint64_t seed, int joints,
                                                             int trace_points);

}  // namespace gravitas::test
