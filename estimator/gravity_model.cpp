#include "estimator/gravity_model.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace gravitas::estimator {
namespace {

/// r Rz(angle) for c = cos(angle), s = sin(angle), with Rz's entries as
/// Eigen::AngleAxisd(angle, UnitZ).toRotationMatrix() forms them (c, -s, s, c, and (1 - c) + c,
/// not 1) and the zeros of Rz left out of the sums: the same numbers as the general 3x3 product
/// (at most the sign of an exact zero differs), at a third of its cost and without AngleAxis's
/// general-axis formula. The quick check runs this every period.
Eigen::Matrix3d times_rot_z(const Eigen::Matrix3d& r, double c, double s) {
  const double last = (1.0 - c) + c;
  Eigen::Matrix3d out;
  out.col(0) = r.col(0) * c + r.col(1) * s;
  out.col(1) = r.col(0) * -s + r.col(1) * c;
  out.col(2) = r.col(2) * last;
  return out;
}

// Poses probed for structural unobservability: enough that a joint gravity loads in any pose
// shows it in some of them.
constexpr int kProbePoses = 97;
// A torque (per unit first moment) below this fraction of g counts as zero: rounding only.
constexpr double kZeroTorqueFraction = 1e-6;
// A child origin closer than this (1 nm) to the joint is at the joint: no term of its own.
constexpr double kZeroOriginM = 1e-9;
// An origin direction within this (sine of the angle) of the centre of mass direction is along it.
constexpr double kParallelTolerance = 1e-6;

/// Marks joint i's placement as a signed permutation if it is one (see ChainModel).
void set_permutation(ChainModel& m, int i) {
  const auto u = static_cast<std::size_t>(i);
  const Eigen::Matrix3d& r = m.rotation[u];
  for (int c = 0; c < 3; ++c) {
    int unit_row = -1;
    for (int k = 0; k < 3; ++k) {
      const double v = r(k, c);
      if (v == 1.0 || v == -1.0) {
        if (unit_row >= 0) return;
        unit_row = k;
      } else if (!(v == 0.0)) {
        return;
      }
    }
    if (unit_row < 0) return;
    m.permutation_column[u][static_cast<std::size_t>(c)] = unit_row;
    m.permutation_sign[u][static_cast<std::size_t>(c)] = r(unit_row, c);
  }
  m.placement_permutation[u] = true;
}
}  // namespace

ChainModel make_chain_model(const plant::DeviceDescription& description) {
  ChainModel m;
  m.joints = description.joint_count();
  if (m.joints < 1 || m.joints > plant::kMaxJoints) {
    throw std::invalid_argument("device '" + description.name + "': joint count out of range");
  }
  if (!description.gravity_m_per_s2.allFinite() || description.gravity_m_per_s2.norm() <= 0.0) {
    throw std::invalid_argument("device '" + description.name + "': gravity vector is not valid");
  }
  m.gravity_m_per_s2 = description.gravity_m_per_s2;
  for (int i = 0; i < m.joints; ++i) {
    const auto& j = description.joints[static_cast<std::size_t>(i)];
    m.rotation[static_cast<std::size_t>(i)] = j.placement.rotation;
    set_permutation(m, i);
    const double norm = j.com_direction.norm();
    if (!(norm > 0.0) || !j.com_direction.allFinite()) {
      throw std::invalid_argument("joint '" + j.name +
                                  "': com_direction must be a non-zero vector");
    }
    const Eigen::Vector3d d = j.com_direction / norm;
    m.term_joint[static_cast<std::size_t>(m.terms)] = i;
    m.term_direction[static_cast<std::size_t>(m.terms)] = d;
    ++m.terms;
    if (i + 1 < m.joints) {
      const Eigen::Vector3d o =
          description.joints[static_cast<std::size_t>(i + 1)].placement.origin_m;
      const double on = o.norm();
      // A child origin along the centre of mass direction is absorbed by the same scalar.
      if (on > kZeroOriginM && (o / on).cross(d).norm() > kParallelTolerance) {
        m.term_joint[static_cast<std::size_t>(m.terms)] = i;
        m.term_direction[static_cast<std::size_t>(m.terms)] = o / on;
        ++m.terms;
      }
    }
  }
  return m;
}

void forward_kinematics(const ChainModel& model, ChainData& data,
                        const Eigen::Ref<const Eigen::VectorXd>& theta_rad) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (int i = 0; i < model.joints; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (i == 0) {
      r = model.rotation[u];  // the identity times it: the same numbers
    } else if (model.placement_permutation[u]) {
      const Eigen::Matrix3d parent = r;
      for (int c = 0; c < 3; ++c) {
        const auto uc = static_cast<std::size_t>(c);
        r.col(c) = parent.col(model.permutation_column[u][uc]) * model.permutation_sign[u][uc];
      }
    } else {
      r = r * model.rotation[u];
    }
    data.axis[u] = r.col(2);
    const double theta = theta_rad(i);
    if (!(theta == data.trig_theta_rad[u])) {
      data.trig_theta_rad[u] = theta;
      data.cos_theta[u] = std::cos(theta);
      data.sin_theta[u] = std::sin(theta);
    }
    r = times_rot_z(r, data.cos_theta[u], data.sin_theta[u]);
    data.frame[u] = r;
  }
}

void gravity_regressor(const ChainModel& model, const ChainData& data, GravityRegressor& out) {
  out.setZero(model.joints, model.terms);
  for (int c = 0; c < model.terms; ++c) {
    const auto uc = static_cast<std::size_t>(c);
    const int j = model.term_joint[uc];
    const Eigen::Vector3d w = data.frame[static_cast<std::size_t>(j)] * model.term_direction[uc];
    const Eigen::Vector3d gw = model.gravity_m_per_s2.cross(w);
    for (int i = 0; i <= j; ++i) out(i, c) = data.axis[static_cast<std::size_t>(i)].dot(gw);
  }
}

void gravity_regressor_derivative(const ChainModel& model, const ChainData& data, int k,
                                  GravityRegressor& out) {
  out.setZero(model.joints, model.terms);
  const Eigen::Vector3d& zk = data.axis[static_cast<std::size_t>(k)];
  const Eigen::Vector3d& g = model.gravity_m_per_s2;
  for (int c = 0; c < model.terms; ++c) {
    const auto uc = static_cast<std::size_t>(c);
    const int j = model.term_joint[uc];
    if (k > j) continue;
    const Eigen::Vector3d w = data.frame[static_cast<std::size_t>(j)] * model.term_direction[uc];
    const Eigen::Vector3d g_dw = g.cross(zk.cross(w));
    const Eigen::Vector3d gw = g.cross(w);
    for (int i = 0; i <= j; ++i) {
      const Eigen::Vector3d& zi = data.axis[static_cast<std::size_t>(i)];
      double d = zi.dot(g_dw);
      if (k <= i) d += zk.cross(zi).dot(gw);
      out(i, c) = d;
    }
  }
}

std::string structural_unobservability(const ChainModel& model, int joint) {
  ChainData data;
  GravityRegressor a;
  Eigen::VectorXd theta(model.joints);
  bool axis_ever_tilted = false;
  const double g = model.gravity_m_per_s2.norm();
  // A deterministic spread of poses: every joint at angles that are not multiples of each other.
  for (int sample = 0; sample < kProbePoses; ++sample) {
    for (int i = 0; i < model.joints; ++i) {
      // Steps of the golden angle (2.399963 rad) never repeat a pose; the other two constants
      // only keep joints and the first pose off zero.
      theta(i) = std::fmod(0.37 + 2.399963 * sample * (i + 1) + 0.713 * i, 2.0 * 3.141592653589793);
    }
    forward_kinematics(model, data, theta);
    if (data.axis[static_cast<std::size_t>(joint)].cross(model.gravity_m_per_s2).norm() >
        kZeroTorqueFraction * g) {
      axis_ever_tilted = true;
    }
    gravity_regressor(model, data, a);
    if (a.row(joint).cwiseAbs().maxCoeff() > kZeroTorqueFraction * g) return {};
  }
  if (!axis_ever_tilted) {
    return "its axis is parallel to gravity in every pose, so gravity exerts no torque on it";
  }
  return "every centre of mass beyond it lies on its axis, so gravity exerts no torque on it";
}

}  // namespace gravitas::estimator
