#include "ideal_two_link.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "plant/transmission_map.hpp"

namespace gravitas::estimator::testing {
namespace {
constexpr double kRad = std::numbers::pi / 180.0;
}

IdealTwoLink::IdealTwoLink(const IdealTwoLinkTruth& truth, std::uint64_t seed)
    : truth_(truth), rng_(seed) {
  desc_.name = "ideal-two-link";
  desc_.period_s = 1e-3;
  desc_.gravity_m_per_s2 = Eigen::Vector3d(0.0, -9.81, 0.0);
  for (int j = 0; j < 2; ++j) {
    plant::JointDescription jd;
    jd.name = j == 0 ? "shoulder" : "elbow";
    if (j == 1) jd.placement.origin_m = Eigen::Vector3d(truth.link1_length_m, 0.0, 0.0);
    jd.com_direction =
        Eigen::Vector3d(std::cos(truth.com_angle_rad[j]), std::sin(truth.com_angle_rad[j]), 0.0);
    jd.limit_min_v = -8.0;
    jd.limit_max_v = 8.0;
    jd.transmission.joint_drum_radius_m = 0.04;
    jd.transmission.motor_capstan_radius_m = 0.005;
    jd.transmission.torque_constant_n_m_per_a = 0.1;
    jd.transmission.current_limit_a = 2.0;
    jd.transmission.pretension_n = 5.0;
    desc_.joints.push_back(jd);
  }
  for (int j = 0; j < 2; ++j) {
    theta_[j] = truth.offset_deg[j] * kRad;  // q = 0: mid-range
  }
}

plant::ReturnType IdealTwoLink::read(plant::SensorReading& r) {
  r.time_s = time_s_;
  r.position_v.resize(2);
  r.velocity_v_per_s.resize(2);
  for (int j = 0; j < 2; ++j) {
    const double q = (theta_[j] / kRad - truth_.offset_deg[j]) / truth_.gain_deg_per_v[j];
    double reading = q + truth_.position_noise_v * normal_(rng_);
    const double lsb = 20.0 / 65536.0;
    reading = std::round(reading / lsb) * lsb;
    if (stuck_[j]) {
      reading = stuck_value_[j];
    } else {
      stuck_value_[j] = reading;
    }
    r.position_v(j) = reading;
    r.velocity_v_per_s(j) = qdot_filtered_[j] + truth_.velocity_noise_v_per_s * normal_(rng_);
    r.position_status[static_cast<std::size_t>(j)] = plant::ChannelStatus::kOk;
    r.velocity_status[static_cast<std::size_t>(j)] = plant::ChannelStatus::kOk;
  }
  return plant::ReturnType::kOk;
}

plant::ReturnType IdealTwoLink::write(const plant::MotorCommand& c) {
  const int substeps = 4;
  const double h = desc_.period_s / substeps;
  double tau_theta[2];
  for (int j = 0; j < 2; ++j) {
    const auto& t = desc_.joints[static_cast<std::size_t>(j)].transmission;
    const double lim = t.current_limit_a;
    const double ia = std::clamp(c.current_a_amp(j), 0.0, lim);
    const double ib = std::clamp(c.current_b_amp(j), 0.0, lim);
    const double tau_q =
        (ia - ib) * t.torque_constant_n_m_per_a / t.motor_capstan_radius_m * t.joint_drum_radius_m;
    tau_theta[j] = (truth_.gain_deg_per_v[j] > 0 ? 1.0 : -1.0) * tau_q;
  }
  const double g = 9.81;
  for (int s = 0; s < substeps; ++s) {
    const double m1 = truth_.mass_kg[0], m2 = truth_.mass_kg[1];
    const double l1 = truth_.com_m[0], l2 = truth_.com_m[1], L1 = truth_.link1_length_m;
    const double p1 = truth_.com_angle_rad[0], p2 = truth_.com_angle_rad[1];
    const double c2 = std::cos(theta_[1] + p2), s2 = std::sin(theta_[1] + p2);
    const double k = m2 * L1 * l2;
    Eigen::Matrix2d m;
    m(0, 0) = truth_.inertia_kg_m2[0] + m1 * l1 * l1 + truth_.inertia_kg_m2[1] +
              m2 * (L1 * L1 + l2 * l2) + 2 * k * c2;
    m(0, 1) = truth_.inertia_kg_m2[1] + m2 * l2 * l2 + k * c2;
    m(1, 0) = m(0, 1);
    m(1, 1) = truth_.inertia_kg_m2[1] + m2 * l2 * l2;
    Eigen::Vector2d rhs;
    const double a1 = theta_[0], a12 = theta_[0] + theta_[1];
    const double g1 =
        g * (m1 * l1 * std::cos(a1 + p1) + m2 * L1 * std::cos(a1) + m2 * l2 * std::cos(a12 + p2));
    const double g2 = g * m2 * l2 * std::cos(a12 + p2);
    rhs(0) = tau_theta[0] - g1 + k * s2 * (2 * omega_[0] * omega_[1] + omega_[1] * omega_[1]);
    rhs(1) = tau_theta[1] - g2 - k * s2 * omega_[0] * omega_[0];
    for (int j = 0; j < 2; ++j) {
      rhs(j) -=
          truth_.coulomb_n_m[j] * std::tanh(omega_[j] / 0.01) + truth_.viscous_n_m_s[j] * omega_[j];
    }
    Eigen::Vector2d acc;
    if (locked_[0] && locked_[1]) {
      acc.setZero();
    } else if (locked_[0]) {
      acc << 0.0, rhs(1) / m(1, 1);
    } else if (locked_[1]) {
      acc << rhs(0) / m(0, 0), 0.0;
    } else {
      acc = m.ldlt().solve(rhs);
    }
    for (int j = 0; j < 2; ++j) {
      if (locked_[j]) {
        omega_[j] = 0.0;
        continue;
      }
      omega_[j] += h * acc(j);
      theta_[j] += h * omega_[j];
    }
  }
  const double wf = 2.0 * std::numbers::pi * truth_.differentiator_hz;
  const double gf = 1.0 - std::exp(-wf * desc_.period_s);
  for (int j = 0; j < 2; ++j) {
    const double qdot = omega_[j] / kRad / truth_.gain_deg_per_v[j];
    qdot_filtered_[j] += gf * (qdot - qdot_filtered_[j]);
  }
  time_s_ += desc_.period_s;
  return plant::ReturnType::kOk;
}

plant::ReturnType IdealTwoLink::lock(int joint) {
  if (joint < 0 || joint > 1) return plant::ReturnType::kError;
  locked_[joint] = true;
  omega_[joint] = 0.0;
  return plant::ReturnType::kOk;
}

plant::ReturnType IdealTwoLink::unlock(int joint) {
  if (joint < 0 || joint > 1) return plant::ReturnType::kError;
  locked_[joint] = false;
  return plant::ReturnType::kOk;
}

}  // namespace gravitas::estimator::testing
