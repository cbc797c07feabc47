#pragma once
// Rigid-body dynamics of a serial chain of revolute joints, over Eigen:
//   tau = M(theta) theta_ddot + C(theta, theta_dot) theta_dot + G(theta).
// Model/Data split in the Pinocchio style: ChainModel is immutable, ChainData is scratch.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "plant/device_description.hpp"

namespace gravitas::plant {

/// Immutable kinematic and inertial description of the chain.
struct ChainModel {
  int joint_count = 0;
  Eigen::Vector3d gravity_m_per_s2 = Eigen::Vector3d(0.0, -9.81, 0.0);  ///< base frame
  std::array<Eigen::Vector3d, kMaxJoints> origin_m{};  ///< joint origin in the parent frame
  std::array<Eigen::Matrix3d, kMaxJoints> rotation{};  ///< parent-from-joint at theta = 0
  std::array<double, kMaxJoints> mass_kg{};
  std::array<Eigen::Vector3d, kMaxJoints> com_m{};          ///< in the joint frame
  std::array<Eigen::Matrix3d, kMaxJoints> inertia_kg_m2{};  ///< about the COM, joint frame
};

/// Per-call scratch: link poses in the base frame after forward_kinematics().
struct ChainData {
  std::array<Eigen::Matrix3d, kMaxJoints> world_rotation{};  ///< base-from-link
  std::array<Eigen::Vector3d, kMaxJoints> world_origin_m{};
  std::array<Eigen::Vector3d, kMaxJoints> world_com_m{};
  std::array<Eigen::Vector3d, kMaxJoints> world_axis{};  ///< joint z axis in base frame
  // RNEA scratch, link frames.
  std::array<Eigen::Matrix3d, kMaxJoints> local_rotation{};  ///< parent-from-link at theta
  std::array<Eigen::Vector3d, kMaxJoints> omega{};
  std::array<Eigen::Vector3d, kMaxJoints> omega_dot{};
  std::array<Eigen::Vector3d, kMaxJoints> accel{};
  std::array<Eigen::Vector3d, kMaxJoints> force{};
  std::array<Eigen::Vector3d, kMaxJoints> moment{};
};

/// Fills data's poses for joint angles `theta_rad`.
void forward_kinematics(const ChainModel& model, ChainData& data, const JointVector& theta_rad);

/// Recursive Newton-Euler inverse dynamics at the pose of the last forward_kinematics() call:
/// joint torques for the given motion, including gravity scaled by `gravity_scale` (1 for the
/// physical system, 0 to drop G). Writes `tau_n_m`.
void inverse_dynamics(const ChainModel& model, ChainData& data,
                      const JointVector& theta_dot_rad_per_s,
                      const JointVector& theta_ddot_rad_per_s2, double gravity_scale,
                      JointVector& tau_n_m);

/// Joint-space inertia M(theta) from the link Jacobians. Requires forward_kinematics() first.
void mass_matrix(const ChainModel& model, const ChainData& data, JointMatrix& mass_kg_m2);

/// Gravity potential energy (J, zero at the base origin) and kinetic energy of the links.
/// Require forward_kinematics() first.
[[nodiscard]] double potential_energy_j(const ChainModel& model, const ChainData& data);
[[nodiscard]] double kinetic_energy_j(const ChainModel& model, const ChainData& data,
                                      const JointVector& theta_dot_rad_per_s);

}  // namespace gravitas::plant
