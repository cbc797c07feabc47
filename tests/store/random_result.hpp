#pragma once
// Seeded, plausible calibration results for store and report tests. The estimator is written in
// parallel; a store only needs values of the right shape, including the awkward ones (NaN,
// every status, empty and long traces).

#include <cstdint>

#include "estimator/calibration_result.hpp"

namespace gravitas::test {

/// Deterministic in (seed, joints, trace_points). About one joint in eight is not converged and
/// carries NaN fields and a reason.
[[nodiscard]] estimator::CalibrationResult random_result(std::uint64_t seed, int joints,
                                                         int trace_points);

}  // namespace gravitas::test
