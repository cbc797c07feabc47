#include "mujoco_drive.hpp"

#include <algorithm>

namespace gravitas::plant::test {

Trajectory plant_trajectory(const DeviceModel& m, int samples) {
  SimulatedHand hand(m, 1);
  const int n = hand.joint_count();
  const TrackingController tracker(m, hand.state().theta_rad);
  MotorCommand command;
  Trajectory out;
  for (int k = 0; k < samples; ++k) {
    tracker.command(k, hand.state().theta_rad, hand.state().theta_dot_rad_per_s, command);
    hand.write(command);
    const PlantState& s = hand.state();
    for (int j = 0; j < n; ++j) {
      out.theta_rad.push_back(s.theta_rad(j));
      out.min_tension_n = std::min({out.min_tension_n, s.tension_a_n(j), s.tension_b_n(j)});
      const auto [lo, hi] = joint_range_rad(m, j);
      out.inside_limits = out.inside_limits && s.theta_rad(j) >= lo && s.theta_rad(j) <= hi;
    }
  }
  return out;
}

Trajectory mujoco_trajectory(const DeviceModel& m, std::string_view integrator, int steps,
                             int samples) {
  MujocoDrive hand(m, integrator, steps);
  const int n = m.description.joint_count();
  const TrackingController tracker(m, SimulatedHand(m, 1).state().theta_rad);
  MotorCommand command;
  JointVector theta(n), theta_dot(n);
  Trajectory out;
  for (int k = 0; k < samples && !out.unstable; ++k) {
    for (int j = 0; j < n; ++j) {
      theta(j) = hand.theta(j);
      theta_dot(j) = hand.theta_dot(j);
    }
    tracker.command(k, theta, theta_dot, command);
    hand.write(command);
    for (int j = 0; j < n; ++j) out.theta_rad.push_back(hand.theta(j));
    out.unstable = hand.unstable();
  }
  return out;
}

double worst_deg(const Trajectory& a, const Trajectory& b) {
  if (a.unstable || b.unstable || a.theta_rad.size() != b.theta_rad.size()) return INFINITY;
  double worst = 0.0;
  for (std::size_t i = 0; i < a.theta_rad.size(); ++i) {
    const double d = std::abs(a.theta_rad[i] - b.theta_rad[i]);
    worst = std::isfinite(d) ? std::max(worst, d) : INFINITY;
  }
  return worst * kDegPerRad;
}

}  // namespace gravitas::plant::test
