#include "plant/rigid_body_dynamics.hpp"

namespace gravitas::plant {
namespace {

/// fixed * Rz(angle) without a full 3x3 product: only the first two columns rotate.
Eigen::Matrix3d rotate_about_z(const Eigen::Matrix3d& fixed, double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r.col(0) = c * fixed.col(0) + s * fixed.col(1);
  r.col(1) = c * fixed.col(1) - s * fixed.col(0);
  r.col(2) = fixed.col(2);
  return r;
}

}  // namespace

void forward_kinematics(const ChainModel& model, ChainData& data, const JointVector& theta_rad) {
  Eigen::Matrix3d parent_rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d parent_origin = Eigen::Vector3d::Zero();
  for (int i = 0; i < model.joint_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    data.local_rotation[k] = rotate_about_z(model.rotation[k], theta_rad(i));
    data.world_origin_m[k] = parent_origin + parent_rotation * model.origin_m[k];
    data.world_axis[k] = parent_rotation * model.rotation[k].col(2);
    data.world_rotation[k] = parent_rotation * data.local_rotation[k];
    data.world_com_m[k] = data.world_origin_m[k] + data.world_rotation[k] * model.com_m[k];
    parent_rotation = data.world_rotation[k];
    parent_origin = data.world_origin_m[k];
  }
}

void inverse_dynamics(const ChainModel& model, ChainData& data,
                      const JointVector& theta_dot_rad_per_s,
                      const JointVector& theta_ddot_rad_per_s2, double gravity_scale,
                      JointVector& tau_n_m) {
  const int n = model.joint_count;
  tau_n_m.resize(n);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  // Gravity enters as an upward acceleration of the base (the classic RNEA trick).
  Eigen::Vector3d omega_parent = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_dot_parent = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_parent = -gravity_scale * model.gravity_m_per_s2;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Matrix3d rt = data.local_rotation[k].transpose();
    const Eigen::Vector3d& p = model.origin_m[k];
    const Eigen::Vector3d omega_in = rt * omega_parent;
    data.omega[k] = omega_in + z * theta_dot_rad_per_s(i);
    data.omega_dot[k] = rt * omega_dot_parent + z * theta_ddot_rad_per_s2(i) +
                        omega_in.cross(z * theta_dot_rad_per_s(i));
    data.accel[k] =
        rt * (accel_parent + omega_dot_parent.cross(p) + omega_parent.cross(omega_parent.cross(p)));
    const Eigen::Vector3d& c = model.com_m[k];
    const Eigen::Vector3d accel_com =
        data.accel[k] + data.omega_dot[k].cross(c) + data.omega[k].cross(data.omega[k].cross(c));
    data.force[k] = model.mass_kg[k] * accel_com;
    data.moment[k] = model.inertia_kg_m2[k] * data.omega_dot[k] +
                     data.omega[k].cross(model.inertia_kg_m2[k] * data.omega[k]);
    omega_parent = data.omega[k];
    omega_dot_parent = data.omega_dot[k];
    accel_parent = data.accel[k];
  }
  Eigen::Vector3d f_child = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_child = Eigen::Vector3d::Zero();
  for (int i = n - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    Eigen::Vector3d f = data.force[k];
    Eigen::Vector3d m = data.moment[k] + model.com_m[k].cross(data.force[k]);
    if (i + 1 < n) {
      const auto kc = k + 1;
      const Eigen::Vector3d f_c = data.local_rotation[kc] * f_child;
      f += f_c;
      m += data.local_rotation[kc] * n_child + model.origin_m[kc].cross(f_c);
    }
    tau_n_m(i) = m.z();
    f_child = f;
    n_child = m;
  }
}

void mass_matrix(const ChainModel& model, const ChainData& data, JointMatrix& mass_kg_m2) {
  const int n = model.joint_count;
  mass_kg_m2.setZero(n, n);
  // M = sum over links k of m_k Jv_k^T Jv_k + Jw_k^T I_k Jw_k, where joint i (i <= k) contributes
  // column z_i x (c_k - o_i) to Jv_k and z_i to Jw_k.
  for (int k = 0; k < n; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const Eigen::Matrix3d inertia_world =
        data.world_rotation[kk] * model.inertia_kg_m2[kk] * data.world_rotation[kk].transpose();
    std::array<Eigen::Vector3d, kMaxJoints> jv{};
    for (int i = 0; i <= k; ++i) {
      const auto ki = static_cast<std::size_t>(i);
      jv[ki] = data.world_axis[ki].cross(data.world_com_m[kk] - data.world_origin_m[ki]);
    }
    for (int i = 0; i <= k; ++i) {
      const auto ki = static_cast<std::size_t>(i);
      const Eigen::Vector3d iz = inertia_world * data.world_axis[ki];
      for (int j = 0; j <= i; ++j) {
        const auto kj = static_cast<std::size_t>(j);
        const double v = model.mass_kg[kk] * jv[ki].dot(jv[kj]) + data.world_axis[kj].dot(iz);
        mass_kg_m2(i, j) += v;
        if (i != j) mass_kg_m2(j, i) += v;
      }
    }
  }
}

double potential_energy_j(const ChainModel& model, const ChainData& data) {
  double e = 0.0;
  for (int k = 0; k < model.joint_count; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    e -= model.mass_kg[kk] * model.gravity_m_per_s2.dot(data.world_com_m[kk]);
  }
  return e;
}

double kinetic_energy_j(const ChainModel& model, const ChainData& data,
                        const JointVector& theta_dot_rad_per_s) {
  JointMatrix m;
  mass_matrix(model, data, m);
  return 0.5 * theta_dot_rad_per_s.dot(m * theta_dot_rad_per_s);
}

}  // namespace gravitas::plant
