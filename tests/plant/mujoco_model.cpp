#include "mujoco_model.hpp"

#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "test_support.hpp"

namespace gravitas::plant::test {
namespace {

/// Numbers round-trip exactly through the text.
std::ostringstream exact_stream() {
  std::ostringstream out;
  out.precision(17);
  return out;
}

std::string vector3(const Eigen::Vector3d& v) {
  std::ostringstream out = exact_stream();
  out << v.x() << ' ' << v.y() << ' ' << v.z();
  return out.str();
}

/// MJCF's "w x y z".
std::string quaternion(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(rotation);
  std::ostringstream out = exact_stream();
  out << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  return out.str();
}

/// A link's inertial element in its principal axes: `diaginertia` and the axes' orientation.
/// MuJoCo would diagonalise a `fullinertia` itself, with an iterative eigensolver whose
/// convergence limit (1e-9 to 1e-8 of the accelerations on general tensors) is well above the
/// round-off of the two implementations being compared.
std::string principal_inertial(const Eigen::Vector3d& com, double mass, const Eigen::Matrix3d& i) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(i);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  const Eigen::Vector3d moments = eig.eigenvalues();
  std::ostringstream out = exact_stream();
  out << "<inertial pos=\"" << vector3(com) << "\" quat=\"" << quaternion(axes) << "\" mass=\""
      << mass << "\" diaginertia=\"" << vector3(moments) << "\"/>";
  return out.str();
}

struct JointExtras {
  double damping = 0.0;
  double coulomb_n_m = 0.0;
  double coulomb_velocity_scale = 1.0;
};

void write_header(std::ostringstream& out, const Eigen::Vector3d& gravity,
                  const MjcfOptions& options, bool with_user) {
  out << "<mujoco model=\"gravitas\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  if (with_user) out << "  <size nuser_jnt=\"2\" nuser_tendon=\"2\"/>\n";
  out << "  <option timestep=\"" << options.timestep_s << "\" integrator=\"" << options.integrator
      << "\" gravity=\"" << vector3(gravity) << "\">\n"
      << "    <flag contact=\"disable\" constraint=\"disable\"/>\n"
      << "  </option>\n";
}

/// Nested link bodies; `extras` null for the bare chain.
void write_chain(std::ostringstream& out, const ChainModel& c, const JointExtras* extras) {
  for (int j = 0; j < c.joint_count; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const std::string indent(static_cast<std::size_t>(4 + 2 * j), ' ');
    out << indent << "<body name=\"link" << j << "\" pos=\"" << vector3(c.origin_m[i])
        << "\" quat=\"" << quaternion(c.rotation[i]) << "\">\n"
        << indent << "  <joint name=\"theta" << j
        << "\" type=\"hinge\" pos=\"0 0 0\" axis=\"0 0 1\" limited=\"false\" damping=\""
        << (extras != nullptr ? extras[i].damping : 0.0)
        << "\" armature=\"0\" stiffness=\"0\" frictionloss=\"0\"";
    if (extras != nullptr) {
      out << " user=\"" << extras[i].coulomb_n_m << ' ' << extras[i].coulomb_velocity_scale << "\"";
    }
    out << "/>\n"
        << indent << "  " << principal_inertial(c.com_m[i], c.mass_kg[i], c.inertia_kg_m2[i])
        << "\n";
  }
  for (int j = c.joint_count - 1; j >= 0; --j) {
    out << std::string(static_cast<std::size_t>(4 + 2 * j), ' ') << "</body>\n";
  }
}

}  // namespace

std::string chain_mjcf(const ChainModel& chain, const MjcfOptions& options) {
  std::ostringstream out = exact_stream();
  write_header(out, chain.gravity_m_per_s2, options, false);
  out << "  <worldbody>\n";
  write_chain(out, chain, nullptr);
  out << "  </worldbody>\n</mujoco>\n";
  return out.str();
}

std::string drive_mjcf(const DeviceModel& model, const MjcfOptions& options) {
  const ChainModel chain = chain_of(model);
  const int n = chain.joint_count;
  std::array<JointExtras, kMaxJoints> extras{};
  for (int j = 0; j < n; ++j) {
    const JointFrictionTruth& f = model.joints[static_cast<std::size_t>(j)].friction;
    extras[static_cast<std::size_t>(j)] = {f.viscous_n_m_s_per_rad, f.coulomb_n_m,
                                           f.coulomb_velocity_scale_rad_per_s};
  }
  std::ostringstream out = exact_stream();
  write_header(out, chain.gravity_m_per_s2, options, true);
  out << "  <worldbody>\n";
  write_chain(out, chain, extras.data());
  for (int j = 0; j < n; ++j) {
    const MotorTruth& motor = model.joints[static_cast<std::size_t>(j)].motor;
    for (const char side : {'a', 'b'}) {
      // The rotor's mass sits on its axis, so gravity never loads it; only its inertia about
      // the axis enters the dynamics.
      out << "    <body name=\"rotor_" << side << j << "\">\n"
          << "      <joint name=\"motor_" << side << j
          << "\" type=\"hinge\" pos=\"0 0 0\" axis=\"0 0 1\" limited=\"false\" damping=\""
          << motor.viscous_friction_n_m_s_per_rad
          << "\" armature=\"0\" stiffness=\"0\" frictionloss=\"0\" user=\""
          << motor.coulomb_friction_n_m << ' ' << motor.coulomb_velocity_scale_rad_per_s << "\"/>\n"
          << "      <inertial pos=\"0 0 0\" mass=\"0.01\" diaginertia=\""
          << motor.rotor_inertia_kg_m2 << ' ' << motor.rotor_inertia_kg_m2 << ' '
          << motor.rotor_inertia_kg_m2 << "\"/>\n"
          << "    </body>\n";
    }
  }
  out << "  </worldbody>\n  <tendon>\n";
  for (int j = 0; j < n; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const JointTruth& t = model.joints[i];
    const TransmissionDatasheet& d = model.description.joints[i].transmission;
    const double sign = t.sensor.gain_deg_per_v > 0.0 ? 1.0 : -1.0;
    for (const char side : {'a', 'b'}) {
      // Tendon A shortens as the drum turns towards +q, tendon B lengthens.
      const double joint_coef = (side == 'a' ? -1.0 : 1.0) * sign * d.joint_drum_radius_m;
      out << "    <fixed name=\"tendon_" << side << j
          << "\" stiffness=\"0\" damping=\"0\" limited=\"false\" user=\""
          << t.tendon.stiffness_n_per_m << ' ' << t.tendon.damping_n_s_per_m << "\">\n"
          << "      <joint joint=\"motor_" << side << j << "\" coef=\"" << d.motor_capstan_radius_m
          << "\"/>\n"
          << "      <joint joint=\"theta" << j << "\" coef=\"" << joint_coef << "\"/>\n"
          << "    </fixed>\n";
    }
  }
  out << "  </tendon>\n  <actuator>\n";
  for (int j = 0; j < n; ++j) {
    const MotorTruth& motor = model.joints[static_cast<std::size_t>(j)].motor;
    for (const char side : {'a', 'b'}) {
      out << "    <motor name=\"current_" << side << j << "\" joint=\"motor_" << side << j
          << "\" gear=\"" << motor.torque_constant_n_m_per_a << "\" ctrllimited=\"false\"/>\n";
    }
  }
  out << "  </actuator>\n</mujoco>\n";
  return out.str();
}

MjModelPtr compile_mjcf(const std::string& xml) {
  static std::atomic<int> counter{0};
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("gravitas-mujoco-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".xml");
  {
    std::ofstream file(path);
    file << xml;
    if (!file) throw std::runtime_error("cannot write " + path.string());
  }
  std::array<char, 1000> error{};
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
  std::filesystem::remove(path);
  if (m == nullptr) {
    throw std::runtime_error("MuJoCo refused the generated MJCF: " + std::string(error.data()) +
                             "\n" + xml);
  }
  return MjModelPtr(m);
}

void add_plant_passive_forces(const mjModel* m, mjData* d) {
  for (int t = 0; m->nuser_tendon >= 2 && t < m->ntendon; ++t) {
    const mjtNum stretch = d->ten_length[t];
    if (stretch <= 0.0) continue;
    const mjtNum tension = std::max(
        0.0, m->tendon_user[2 * t] * stretch + m->tendon_user[2 * t + 1] * d->ten_velocity[t]);
    for (int dof = 0; dof < m->nv; ++dof) {
      d->qfrc_passive[dof] -= tension * d->ten_J[t * m->nv + dof];
    }
  }
  for (int j = 0; m->nuser_jnt >= 2 && j < m->njnt; ++j) {
    const mjtNum force = m->jnt_user[2 * j];
    if (force == 0.0) continue;
    const mjtNum scale = m->jnt_user[2 * j + 1];
    const int dof = m->jnt_dofadr[j];
    const mjtNum v = d->qvel[dof];
    d->qfrc_passive[dof] -= force * v / std::sqrt(v * v + scale * scale);
  }
}

}  // namespace gravitas::plant::test
