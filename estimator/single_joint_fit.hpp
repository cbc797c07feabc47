#pragma once
// Batch fits on the recorded samples of one joint moving alone (the others locked):
//  - friction identification under PD control (paper section 4.2): a flexible gravity polynomial
//    plus inertia, viscous and Coulomb terms; the up and down sweeps at two speeds separate
//    Coulomb from viscous friction and both from gravity;
//  - the cosine refinement: the gravity term as sign(alpha) A cos(alpha q + beta + phi), fitted
//    directly (variable projection over the one nonlinear parameter), with a cluster-robust
//    covariance. All torques are towards +q, positions in scaled sensor units.

#include <cstdint>
#include <vector>

#include "estimator/sensor_scaling.hpp"

namespace gravitas::estimator {

struct JointSeries {
  double dt_s = 1e-3;
  std::vector<double> s;            ///< scaled sensor value
  std::vector<double> torque_n_m;   ///< applied torque towards +q (after clipping)
  std::vector<std::uint8_t> valid;  ///< 0 where the sample must not be used
  std::size_t first = 0;            ///< first sample to fit (after the soft start)
  double block_s = 2.0;             ///< block length of the covariance
};

struct BatchOptions {
  double smoothing_omega_rad_per_s = 60.0;  ///< zero-phase smoothing bandwidth
  int smoothing_stages = 2;
  int decimation = 5;                    ///< use every n-th sample
  double edge_s = 0.3;                   ///< dropped at both ends (smoothing transients)
  double coulomb_velocity_scale = 0.02;  ///< tanh(v / scale), scaled units per second
  /// Gravity fits (cosine, offsets) drop samples slower than this fraction of the sweep speed
  /// (the 90th percentile of |ds/dt|): around the triangle's corners the drive's own dynamics
  /// (rotor inertia behind the tendons, motor friction) are not in the model and bent the
  /// fitted cosine (alpha2 -0.32 % on two-link with every sample). At half the sweep speed the
  /// motors' friction is still rising with speed (it is not yet the constant the Coulomb
  /// column models), and it biased two-link's second offset by +0.018 deg (units 101-300;
  /// without motor friction +0.004); at 0.8 the bias is +0.006 deg and the worst gain error
  /// 0.031 -> 0.022 %. 0 keeps every sample.
  double min_speed_fraction = 0.8;
};

/// Indices of `rows` whose |rate[i]| is at least `fraction` times the 90th percentile of |rate|
/// over `rows` (all of them when fraction <= 0).
[[nodiscard]] std::vector<std::size_t> fast_rows(const std::vector<std::size_t>& rows,
                                                 const std::vector<double>& rate, double fraction);

struct FrictionFit {
  bool ok = false;
  double coulomb_n_m = 0.0;
  double viscous_n_m_s = 0.0;  ///< per scaled unit per second
  double coulomb_sd_n_m = 0.0;
  double viscous_sd_n_m_s = 0.0;
  double residual_rms_n_m = 0.0;
};

/// ok = false when the usable samples are too few or do not separate the parameters (some
/// column in the numerical null space, as for a joint that never moved).
[[nodiscard]] FrictionFit fit_friction(const JointSeries& series, const BatchOptions& options,
                                       int gravity_degree = 6);

struct CosineFit {
  bool ok = false;
  double rate_rad_per_unit = 0.0;  ///< |k| in cos(k s - psi): |alpha| h in rad per scaled unit
  double rate_sd = 0.0;
  double amplitude_n_m = 0.0;   ///< A = m l_c g
  double phase_rad = 0.0;       ///< psi
  double sign_alpha = 1.0;      ///< sign of the holding torque at the centre of the range
  double inertia_n_m_s2 = 0.0;  ///< per scaled unit per second squared
  double viscous_n_m_s = 0.0;
  double coulomb_n_m = 0.0;
  double residual_rms_n_m = 0.0;
  int blocks = 0;
};

/// Fits around the initial rate estimate k0 > 0 (from the adaptive polynomial), searching
/// [k0 / search_ratio, k0 * search_ratio]. ok = false when k0 is not finite and positive, the
/// usable samples are too few, the optimum lies on the edge of the search interval, or the
/// samples do not separate the parameters (as for a joint that never moved).
[[nodiscard]] CosineFit fit_cosine(const JointSeries& series, const BatchOptions& options,
                                   double initial_rate, double search_ratio = 1.3);

}  // namespace gravitas::estimator
