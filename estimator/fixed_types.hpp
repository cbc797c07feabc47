#pragma once
// Fixed-capacity Eigen types used in the 1 kHz loop: dynamic size up to a compile-time maximum,
// stored inline, so no heap allocation ever happens while a phase runs.

#include <Eigen/Core>

namespace gravitas::estimator {

/// Largest number of adaptive parameters of any model the estimator runs.
inline constexpr int kMaxParameters = 16;
/// Largest number of joints moving at the same time (rows of a regressor).
inline constexpr int kMaxRows = 6;

using ParameterVector =
    Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxParameters, 1>;
using ParameterMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                      kMaxParameters, kMaxParameters>;
/// Regressor: one row per moving joint, one column per parameter.
using RegressorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                      kMaxRows, kMaxParameters>;
using RowVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxRows, 1>;

}  // namespace gravitas::estimator
