#pragma once
// Helpers shared by the plant tests: model tweaks and an independent chain for checks.

#include "plant/device_loader.hpp"
#include "plant/rigid_body_dynamics.hpp"

namespace gravitas::plant::test {

/// The chain of a device model, as the simulator builds it.
inline ChainModel chain_of(const DeviceModel& m) {
  ChainModel c;
  c.joint_count = m.description.joint_count();
  c.gravity_m_per_s2 = m.description.gravity_m_per_s2;
  for (int j = 0; j < c.joint_count; ++j) {
    const auto i = static_cast<std::size_t>(j);
    c.origin_m[i] = m.description.joints[i].placement.origin_m;
    c.rotation[i] = m.description.joints[i].placement.rotation;
    c.mass_kg[i] = m.joints[i].link.mass_kg;
    c.com_m[i] = m.joints[i].link.com_m;
    c.inertia_kg_m2[i] = m.joints[i].link.inertia_kg_m2;
  }
  return c;
}

/// Sensors without noise, so that readings are exact functions of the state.
inline void silence_sensors(DeviceModel& m) {
  for (auto& j : m.joints) {
    j.sensor.position_noise_v = 0.0;
    j.sensor.velocity_noise_v = 0.0;
  }
}

/// Gravity torque G(theta) of the chain.
inline JointVector gravity_torque(const ChainModel& c, const JointVector& theta) {
  ChainData d;
  JointVector g;
  forward_kinematics(c, d, theta);
  inverse_dynamics(c, d, JointVector::Zero(c.joint_count), JointVector::Zero(c.joint_count), 1.0,
                   g);
  return g;
}

/// Torque towards +q (the drive's convention) for a torque towards +theta.
inline JointVector to_drive_torque(const DeviceModel& m, const JointVector& tau_theta) {
  JointVector out = tau_theta;
  for (int j = 0; j < out.size(); ++j) {
    if (m.joints[static_cast<std::size_t>(j)].sensor.gain_deg_per_v < 0.0) out(j) = -out(j);
  }
  return out;
}

}  // namespace gravitas::plant::test
