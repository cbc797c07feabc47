#include "plant/transmission_map.hpp"

#include <algorithm>
#include <cmath>

namespace gravitas::plant {

void currents_for_torque(const DeviceDescription& description, const JointVector& torque_n_m,
                         MotorCommand& command) {
  const int n = description.joint_count();
  command.current_a_amp.resize(n);
  command.current_b_amp.resize(n);
  for (int j = 0; j < n; ++j) {
    const TransmissionDatasheet& t = description.joints[static_cast<std::size_t>(j)].transmission;
    const double half_tension_n = 0.5 * torque_n_m(j) / t.joint_drum_radius_m;
    double tension_a_n = t.pretension_n + half_tension_n;
    double tension_b_n = t.pretension_n - half_tension_n;
    // A tendon cannot push: when one side would go negative, shift both up so that the slack
    // side stays at zero and the difference (the torque) is kept.
    const double lowest = std::min(tension_a_n, tension_b_n);
    if (lowest < 0.0) {
      tension_a_n -= lowest;
      tension_b_n -= lowest;
    }
    const double amp_per_n = t.motor_capstan_radius_m / t.torque_constant_n_m_per_a;
    command.current_a_amp(j) = std::min(tension_a_n * amp_per_n, t.current_limit_a);
    command.current_b_amp(j) = std::min(tension_b_n * amp_per_n, t.current_limit_a);
  }
}

double max_joint_torque_n_m(const DeviceDescription& description, int joint) {
  const TransmissionDatasheet& t = description.joints[static_cast<std::size_t>(joint)].transmission;
  const double max_tension_n =
      t.current_limit_a * t.torque_constant_n_m_per_a / t.motor_capstan_radius_m;
  return max_tension_n * t.joint_drum_radius_m;
}

}  // namespace gravitas::plant
