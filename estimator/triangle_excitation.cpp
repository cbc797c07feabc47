#include "estimator/triangle_excitation.hpp"

#include <cmath>
#include <stdexcept>

namespace gravitas::estimator {
namespace {

// Unit triangle in [-1, 1] with blended corners; u in [0, T). Corners at T/4 (peak) and 3T/4.
// The velocity is +v0 / -v0 on the straight parts and changes linearly over `b` at corners.
ReferenceSample unit_wave(double period, double b, double u) {
  const double v0 = 4.0 / period;
  const double half_b = 0.5 * b;
  const double a = b > 0.0 ? 2.0 * v0 / b : 0.0;  // corner deceleration magnitude
  const double c1 = 0.25 * period;
  const double c2 = 0.75 * period;
  ReferenceSample r;
  // Position at a corner centre is reduced by the blend: peak = 1 - v0 * b / 4.
  const double peak = 1.0 - v0 * b / 4.0;
  if (u < c1 - half_b) {
    r.position = v0 * u;
    r.velocity = v0;
  } else if (u < c1 + half_b) {
    const double d = u - c1;
    r.position = peak - 0.5 * a * d * d;
    r.velocity = -a * d;
    r.acceleration = -a;
  } else if (u < c2 - half_b) {
    r.position = 1.0 - v0 * (u - c1);
    r.velocity = -v0;
  } else if (u < c2 + half_b) {
    const double d = u - c2;
    r.position = -peak + 0.5 * a * d * d;
    r.velocity = a * d;
    r.acceleration = a;
  } else {
    r.position = v0 * (u - period);
    r.velocity = v0;
  }
  return r;
}

// Quintic smoothstep and its derivatives for x in [0, 1].
void smootherstep(double x, double& e, double& de, double& dde) {
  if (x <= 0.0) {
    e = de = dde = 0.0;
    return;
  }
  if (x >= 1.0) {
    e = 1.0;
    de = dde = 0.0;
    return;
  }
  const double x2 = x * x;
  e = x2 * x * (10.0 - 15.0 * x + 6.0 * x2);
  de = 30.0 * x2 * (1.0 - 2.0 * x + x2);
  dde = 60.0 * x * (1.0 - 3.0 * x + 2.0 * x2);
}

}  // namespace

void validate(const TriangleExcitation& e) {
  if (!(e.high > e.low) || !(e.period_s > 0.0) || !(e.corner_blend_s >= 0.0) ||
      !(e.corner_blend_s < 0.5 * e.period_s) || !(e.soft_start_s >= 0.0) ||
      !std::isfinite(e.start) || !(e.phase >= 0.0 && e.phase < 1.0)) {
    throw std::invalid_argument(
        "triangle excitation: need high > low, period_s > 0, 0 <= corner_blend_s < period_s / 2, "
        "soft_start_s >= 0, finite start and 0 <= phase < 1");
  }
}

ReferenceSample evaluate(const TriangleExcitation& e, double t_s) {
  const double t = t_s < 0.0 ? 0.0 : t_s;
  double u = std::fmod(t + e.phase * e.period_s, e.period_s);
  if (u < 0.0) u += e.period_s;
  const ReferenceSample w = unit_wave(e.period_s, e.corner_blend_s, u);
  const double center = 0.5 * (e.high + e.low);
  const double amplitude = 0.5 * (e.high - e.low);
  double env = 1.0, denv = 0.0, ddenv = 0.0;
  if (e.soft_start_s > 0.0) {
    smootherstep(t / e.soft_start_s, env, denv, ddenv);
    denv /= e.soft_start_s;
    ddenv /= e.soft_start_s * e.soft_start_s;
  }
  // p = start + env * (center - start + amplitude * w)
  const double inner = center - e.start + amplitude * w.position;
  ReferenceSample r;
  r.position = e.start + env * inner;
  r.velocity = denv * inner + env * amplitude * w.velocity;
  r.acceleration =
      ddenv * inner + 2.0 * denv * amplitude * w.velocity + env * amplitude * w.acceleration;
  return r;
}

ReferenceSample quintic_move(double from, double to, double duration_s, double t_s) {
  ReferenceSample r;
  if (!(duration_s > 0.0)) {
    r.position = to;
    return r;
  }
  double e = 0.0, de = 0.0, dde = 0.0;
  smootherstep(t_s / duration_s, e, de, dde);
  const double d = to - from;
  r.position = from + d * e;
  r.velocity = d * de / duration_s;
  r.acceleration = d * dde / (duration_s * duration_s);
  return r;
}

}  // namespace gravitas::estimator
