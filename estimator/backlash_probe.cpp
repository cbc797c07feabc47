#include "estimator/backlash_probe.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "estimator/gravity_polynomial.hpp"

namespace gravitas::estimator::procedure {

// Backlash probe (load-reversal dither). A cable that slips on its drum leaves free play between
// motor and link; it shows only while the tendon load changes sign, and the gain phase never
// reverses it on two-link (the drive always pulls against gravity). At the pose of least gravity
// load inside the swept range, a sinusoidal torque of reversal_load_ratio times that load is
// added to the PD hold, so the load reverses once a period. A tight transmission answers almost
// linearly; free play adds a dead interval and an impact at each reversal, and with them
// harmonics, rattle and wander. The result is the RMS of the velocity response left after its
// mean and fundamental are removed, divided by the fundamental amplitude (dimensionless, NaN
// when the probe could not run). It includes the sensor noise, so it has no absolute threshold:
// the diagnostics watch it against the joint's own healthy baseline.
double reversal_probe(const CalibrationModel& m, Io& io, int j, const Eigen::VectorXd& poly,
                      double visited_min, double visited_max) {
  const CalibrationOptions& o = m.options;
  const auto u = static_cast<std::size_t>(j);
  const double low = visited_min + o.backlash.margin_scaled;
  const double high = visited_max - o.backlash.margin_scaled;
  if (!(high > low)) {
    (void)move_to(m, io, j, 0.0, poly);
    return kNan;
  }
  constexpr int kGrid = 200;  // candidate poses: 0.5 % steps of the swept range
  double pose = low;
  double load = std::abs(evaluate_polynomial(poly, low));
  for (int i = 1; i <= kGrid; ++i) {
    const double s = low + (high - low) * static_cast<double>(i) / kGrid;
    const double g = std::abs(evaluate_polynomial(poly, s));
    if (g < load) {
      load = g;
      pose = s;
    }
  }
  const double max_torque = m.max_torque_n_m[u];
  const double amplitude =
      std::clamp(o.backlash.load_ratio * load, o.backlash.min_fraction * max_torque,
                 o.backlash.max_fraction * max_torque);
  if (!move_to(m, io, j, pose, poly)) return kNan;
  const double omega = 2.0 * std::numbers::pi * o.backlash.frequency_hz;
  const double period_s = 1.0 / o.backlash.frequency_hz;
  // The sine ramps in over two periods, and three more let the transient of the ramp decay.
  constexpr double kRampPeriods = 2.0;
  constexpr double kSettlePeriods = 3.0;
  const double ramp_s = kRampPeriods * period_s;
  const double measure_from_s = ramp_s + kSettlePeriods * period_s;
  const double end_s = measure_from_s + o.backlash.periods * period_s;
  // Sums of the least-squares fit of mean + sin + cos to the velocity, samples inside the window.
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d projection = Eigen::Vector3d::Zero();
  double sum_sq = 0.0;
  long count = 0;
  const bool completed = run_pd(
      m, io, {j}, end_s,
      [&](std::size_t, double) {
        return ReferenceSample{pose, 0.0, 0.0};
      },
      [&](std::size_t, double t, const ReferenceSample& r) {
        if (t >= measure_from_s && io.valid(j)) {
          const Eigen::Vector3d phi(1.0, std::sin(omega * t), std::cos(omega * t));
          const double v = io.scaled_rate(j);
          normal += phi * phi.transpose();
          projection += phi * v;
          sum_sq += v * v;
          ++count;
        }
        const double level = std::min(1.0, t / ramp_s);
        return evaluate_polynomial(poly, r.position) + level * amplitude * std::sin(omega * t);
      },
      nullptr);
  (void)move_to(m, io, j, 0.0, poly);
  const long wanted = std::lround(o.backlash.periods * period_s / m.description.period_s);
  if (!completed || count < wanted / 2) return kNan;
  const Eigen::Vector3d x = normal.ldlt().solve(projection);
  const double fundamental = std::hypot(x(1), x(2));
  const double residual_sq = std::max(0.0, sum_sq - x.dot(projection));
  if (!(fundamental > 0.0)) return kNan;
  return std::sqrt(residual_sq / static_cast<double>(count)) / fundamental;
}

}  // namespace gravitas::estimator::procedure
