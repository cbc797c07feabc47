#pragma once
// Offline preparation of recorded samples for the batch fits: zero-phase smoothing (a cascade of
// first-order lags run forward and then backward, so no lag between torque and motion) applied
// identically to the torque and the position, and derivatives of the smoothed position. A
// straight stretch of the trajectory passes the symmetric filter unchanged, so the gravity terms
// evaluated on the smoothed position are exact there.

#include <cstddef>
#include <vector>

namespace gravitas::estimator {

/// Zero-phase smoothing of `x` sampled every dt_s: `stages` lags of bandwidth omega forward, then
/// the same backward. Edges are initialised at rest on the first / last sample.
void smooth_zero_phase(const std::vector<double>& x, double omega_rad_per_s, int stages,
                       double dt_s, std::vector<double>& out);

/// How far a sample reaches through smooth_zero_phase(), in time constants per stage: after
/// four a lag has forgotten all but e^-4 (under 2 %) of it.
inline constexpr double kSmoothingReachTimeConstants = 4.0;

struct Derivatives {
  double rate = 0.0;
  double acceleration = 0.0;
};

/// Central-difference first and second derivatives of `x` at sample i; at the two end samples
/// those of their neighbour; zero for fewer than three samples.
[[nodiscard]] Derivatives derivatives_at(const std::vector<double>& x, std::size_t i, double dt_s);

/// derivatives_at() for every sample.
void differentiate(const std::vector<double>& x, double dt_s, std::vector<double>& rate,
                   std::vector<double>& acceleration);

}  // namespace gravitas::estimator
