// TEMPORARY (until the plant lands on main): datasheet torque map for the test fixture.
#include <algorithm>
#include <cmath>

#include "plant/transmission_map.hpp"

namespace gravitas::plant {

void currents_for_torque(const DeviceDescription& d, const JointVector& torque, MotorCommand& c) {
  const int n = d.joint_count();
  c.current_a_amp.resize(n);
  c.current_b_amp.resize(n);
  for (int j = 0; j < n; ++j) {
    const auto& t = d.joints[static_cast<std::size_t>(j)].transmission;
    const double dt = torque(j) / (2.0 * t.joint_drum_radius_m);
    double ta = t.pretension_n + dt, tb = t.pretension_n - dt;
    const double low = std::min(ta, tb);
    if (low < 0.0) {
      ta -= low;
      tb -= low;
    }
    const double k = t.motor_capstan_radius_m / t.torque_constant_n_m_per_a;
    c.current_a_amp(j) = std::clamp(ta * k, 0.0, t.current_limit_a);
    c.current_b_amp(j) = std::clamp(tb * k, 0.0, t.current_limit_a);
  }
}

double max_joint_torque_n_m(const DeviceDescription& d, int j) {
  const auto& t = d.joints[static_cast<std::size_t>(j)].transmission;
  return t.current_limit_a * t.torque_constant_n_m_per_a / t.motor_capstan_radius_m *
         t.joint_drum_radius_m;
}

}  // namespace gravitas::plant
