#include "estimator/antagonism_probe.hpp"

#include <algorithm>
#include <cmath>

#include "estimator/gravity_polynomial.hpp"

namespace gravitas::estimator::procedure {

// Antagonism test, with the joint held at mid-range (scaled 0) under PD with the gravity
// feed-forward `poly`: the same extra current on both motors of a healthy pull-pull drive raises
// both tendon tensions alike and leaves the net torque, and so the joint, where it was. A tendon
// that cannot pull (broken) lets the other one's extra tension act alone; the PD holds against it
// with a steady error, kp * error = the torque imbalance. Gravity-only excitation cannot show
// this: on two-link the drive only ever pulls against gravity, so the +q tendon of joint 1 is
// never needed during the gain phase. Returns the failure reason, empty when both tendons pull.
std::string antagonism_test(const CalibrationModel& m, Io& io, int j, const Eigen::VectorXd& poly) {
  const CalibrationOptions& o = m.options;
  const auto u = static_cast<std::size_t>(j);
  const auto& tr = m.description.joints[u].transmission;
  const double kp = o.control.stiffness_fraction * m.max_torque_n_m[u];
  // One tendon's extra pull at the joint per ampere on both motors.
  const double n_m_per_a =
      tr.torque_constant_n_m_per_a / tr.motor_capstan_radius_m * tr.joint_drum_radius_m;
  // 0.45 s settle, 0.15 s ramp up, 0.6 s hold, 0.15 s ramp down, 0.15 s settle (the next move
  // holds the joint under PD with the same feed-forward).
  constexpr double kRampUp = 0.45, kHold = 0.6, kRampDown = 1.2, kRampEnd = 1.35, kEnd = 1.5;
  // The baseline mean starts once the hold at mid-range has settled from the move.
  constexpr double kBaselineFrom = 0.25;
  // The loaded mean starts once the joint has settled from the ramp up.
  constexpr double kLoadedSettle = 0.4;
  // Fewer valid samples in either window: no verdict (a mean of noise, not a tendon test).
  constexpr long kMinWindowSamples = 50;
  double before_sum = 0.0, during_sum = 0.0, applied_sum_a = 0.0;
  long before_n = 0, during_n = 0;
  const bool completed = run_pd(
      m, io, {j}, kEnd, [](std::size_t, double) { return ReferenceSample{}; },
      [&](std::size_t, double t, const ReferenceSample& r) {
        double level = 0.0;
        if (t >= kRampUp && t < kHold) level = (t - kRampUp) / (kHold - kRampUp);
        if (t >= kHold && t < kRampDown) level = 1.0;
        if (t >= kRampDown && t < kRampEnd) level = 1.0 - (t - kRampDown) / (kRampEnd - kRampDown);
        io.set_cocontraction(j, level * o.antagonism.current_a);
        if (io.valid(j) && t >= kBaselineFrom && t < kRampUp) {
          before_sum += io.scaled(j);
          ++before_n;
        }
        if (io.valid(j) && t >= kHold + kLoadedSettle && t < kRampDown) {
          during_sum += io.scaled(j);
          applied_sum_a += io.applied_cocontraction(j);  // the previous sample's
          ++during_n;
        }
        return evaluate_polynomial(poly, r.position);
      },
      nullptr);
  io.set_cocontraction(j, 0.0);
  if (!completed || before_n < kMinWindowSamples || during_n < kMinWindowSamples) return {};
  // Judged on the current the motors had headroom for (see Io::write): the full test current
  // unless the loaded motor was near its limit.
  const double applied_a = applied_sum_a / static_cast<double>(during_n);
  const double expected_n_m = applied_a * n_m_per_a;
  if (!(expected_n_m > 0.0)) return {};
  const double imbalance_n_m = kp * (during_sum / static_cast<double>(during_n) -
                                     before_sum / static_cast<double>(before_n));
  if (std::abs(imbalance_n_m) <= o.antagonism.max_fraction * expected_n_m) return {};
  char text[256];
  std::snprintf(text, sizeof text,
                "antagonism test: %.2f A on both motors moved the joint with %.3f N m (%.0f %% of "
                "one tendon's pull): the tendon pulling towards %s q does not hold tension "
                "(broken)",
                applied_a, imbalance_n_m, 100.0 * std::abs(imbalance_n_m) / expected_n_m,
                imbalance_n_m < 0.0 ? "+" : "-");
  return text;
}

}  // namespace gravitas::estimator::procedure
