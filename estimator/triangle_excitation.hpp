#pragma once
// The excitation of paper section 4.1: a triangle wave between two scaled sensor values, its
// corners blended over a short time (a bounded acceleration instead of an impulse), and a soft
// start that moves from the starting pose and ramps the amplitude in (zero initial estimates make
// the first seconds violent otherwise).

namespace gravitas::estimator {

struct TriangleExcitation {
  double low = -0.8;             ///< scaled sensor value of the lower turning point
  double high = 0.8;             ///< of the upper turning point
  double period_s = 4.0;         ///< one full up-and-down cycle
  double corner_blend_s = 0.05;  ///< the velocity reverses linearly over this time
  double soft_start_s = 3.0;     ///< quintic ramp from `start` to the full wave
  double start = 0.0;            ///< scaled sensor value where the joint rests at t = 0
  double phase = 0.0;            ///< fraction of a period to advance the wave (0..1)
};

struct ReferenceSample {
  double position = 0.0;      ///< scaled units
  double velocity = 0.0;      ///< per second
  double acceleration = 0.0;  ///< per second squared
};

/// Throws std::invalid_argument unless high > low, period > 0, 0 <= blend < period / 2,
/// soft start >= 0.
void validate(const TriangleExcitation& excitation);

/// The reference at time t_s >= 0 since the wave started. The unit wave starts at its centre
/// going up (plus `phase`).
[[nodiscard]] ReferenceSample evaluate(const TriangleExcitation& excitation, double t_s);

/// Quintic transfer from `from` to `to` in `duration_s` (rest to rest), for moves between phases.
[[nodiscard]] ReferenceSample quintic_move(double from, double to, double duration_s, double t_s);

}  // namespace gravitas::estimator
