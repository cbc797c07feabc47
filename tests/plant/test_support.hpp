#pragma once
// Helpers shared by the plant tests: model tweaks and an independent chain for checks.

#include <Eigen/Geometry>
#include <algorithm>
#include <numbers>
#include <random>
#include <utility>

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

/// Joint j's angle range between its mechanical stops (its limits in sensor volts through its
/// true sensor law), radians, low end first.
inline std::pair<double, double> joint_range_rad(const DeviceModel& m, int j) {
  const auto i = static_cast<std::size_t>(j);
  const SensorTruth& s = m.joints[i].sensor;
  const double rad_per_deg = std::numbers::pi / 180.0;
  const double a =
      (s.gain_deg_per_v * m.description.joints[i].limit_min_v + s.offset_deg) * rad_per_deg;
  const double b =
      (s.gain_deg_per_v * m.description.joints[i].limit_max_v + s.offset_deg) * rad_per_deg;
  return {std::min(a, b), std::max(a, b)};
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

inline Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

/// A chain of n links; with `planar`, every placement is a rotation about z (the joint axes all
/// stay the base z axis) while origins, centres of mass, inertia tensors and gravity still have
/// components out of the plane.
inline ChainModel random_chain(int n, bool planar, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> positive(0.2, 1.0);
  std::uniform_real_distribution<double> moment(0.4, 1.0);
  ChainModel c;
  c.joint_count = n;
  c.gravity_m_per_s2 = 9.81 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
  for (int j = 0; j < n; ++j) {
    const auto i = static_cast<std::size_t>(j);
    c.rotation[i] =
        planar ? Eigen::AngleAxisd(3.0 * unit(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix()
               : random_rotation(rng);
    c.origin_m[i] = 0.2 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    c.mass_kg[i] = 0.5 * positive(rng);
    c.com_m[i] = 0.1 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    // Principal moments a, b, (a + b) / 2 satisfy the triangle inequality when a / b lies
    // within [1/3, 3], as it does for both in [0.4, 1]; turned to a random orientation.
    const double a = moment(rng);
    const double b = moment(rng);
    const Eigen::Vector3d principal = 1e-4 * Eigen::Vector3d(a, b, 0.5 * (a + b));
    const Eigen::Matrix3d r = random_rotation(rng);
    c.inertia_kg_m2[i] = r * principal.asDiagonal() * r.transpose();
  }
  return c;
}

}  // namespace gravitas::plant::test
