#pragma once
// Phase 2 of the procedure (paper section 3.3): all sensor offsets together. With the gains known
// from phase 1, the recorded torques of every segment (each single-joint sweep, with the other
// joints locked at known voltages, and the all-joint motion) are fitted jointly with the chain's
// gravity model: offsets by Gauss-Newton, first moments and per-segment inertia and friction as
// linear parameters, and a cluster-robust covariance over time blocks.

#include <cstdint>
#include <string>
#include <vector>

#include "estimator/gravity_model.hpp"
#include "estimator/sensor_scaling.hpp"
#include "estimator/single_joint_fit.hpp"

namespace gravitas::estimator {

/// One recorded segment: positions of every joint (locked ones constant), torques of the moving
/// ones, all at the same sampling period.
struct RecordedSegment {
  std::vector<int> moving;                      ///< 0-based joints that moved
  std::vector<std::vector<double>> position_v;  ///< [joint][sample]
  std::vector<std::vector<double>> torque_n_m;  ///< [index in moving][sample], towards +q
  std::vector<std::uint8_t> valid;
  std::size_t first = 0;
};

struct OffsetFitInput {
  const ChainModel* chain = nullptr;
  std::vector<SensorScaling> scaling;
  std::vector<double> gain_deg_per_v;  ///< every joint (0 for unobservable ones: angle stays 0)
  std::vector<double> initial_offset_deg;
  std::vector<bool> estimate_offset;  ///< which offsets are free
  /// Which joints' torque scales are free (empty: none). The rows of joint j are s_j times the
  /// chain's gravity: the torques are computed with the datasheet's torque constant, and a unit's
  /// motors differ from it (5 % tolerance), which the shared first moments cannot absorb. Only
  /// ratios are identifiable (the moments carry the common scale), so at least one joint with
  /// rows must stay fixed, and a joint's scale separates from the moments it shares only when a
  /// joint proximal to it was swept at two or more poses of it.
  std::vector<bool> estimate_scale;
  std::vector<double> initial_torque_scale;  ///< per joint, where the fit starts (empty: 1)
  /// Per joint: the weight of its rows, which multiplies their residuals (empty: 1 each), e.g. the
  /// inverse of a first fit's residual RMS, so heavy joints' model error does not steer light
  /// joints' offsets.
  std::vector<double> joint_weight;
  double dt_s = 1e-3;
  double block_s = 2.0;
};

struct OffsetFit {
  bool ok = false;
  std::string reason;
  std::vector<double> offset_deg;
  std::vector<double> offset_sd_deg;
  /// Offset from the up-sweeps minus offset from the down-sweeps, each fitted alone: a measure of
  /// the model error the statistical spread does not see.
  std::vector<double> offset_split_deg;
  /// Offset minus the mean of the up-sweep and down-sweep offsets (each one Gauss-Newton step
  /// from the joint solution): the share of the direction-dependent model error that unequal up
  /// and down weight leaves in the offset, degrees. NaN for fixed offsets and where either
  /// direction alone does not separate the offset.
  std::vector<double> offset_balance_shift_deg;
  std::vector<double> first_moment_kg_m;  ///< one per chain gravity term
  /// Per joint: s_j (1 where fixed), the ratio of the joint's torque as computed to the torque
  /// the first moments give; the moments are in the units of the fixed joints' torque.
  std::vector<double> torque_scale;
  std::vector<double> torque_scale_sd;   ///< standard error of each (0 where fixed)
  std::vector<double> residual_rms_n_m;  ///< per joint, over the rows of that joint
  std::vector<bool> offset_identifiable;
  int iterations = 0;
  int blocks = 0;
};

[[nodiscard]] OffsetFit fit_offsets(const OffsetFitInput& input,
                                    const std::vector<const RecordedSegment*>& segments,
                                    const BatchOptions& options, int max_iterations = 8);

}  // namespace gravitas::estimator
