#include "estimator/gravity_compensation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gravitas::estimator {
GravityCompensationModel make_gravity_compensation(const plant::DeviceDescription& description,
                                                   const CalibrationResult& result) {
  GravityCompensationModel m;
  m.chain = make_chain_model(description);
  const int n = m.chain.joints;
  if (static_cast<int>(result.joints.size()) != n) {
    throw std::invalid_argument("gravity compensation: the calibration has " +
                                std::to_string(result.joints.size()) + " joints, the device '" +
                                description.name + "' " + std::to_string(n));
  }
  if (static_cast<int>(result.gravity_model.size()) != m.chain.terms) {
    throw std::invalid_argument(
        "gravity compensation: the calibration holds " +
        std::to_string(result.gravity_model.size()) + " gravity terms, the device's structure " +
        std::to_string(m.chain.terms) +
        " (no gravity model: the offset fit failed, or the result is from another device)");
  }
  m.gain_deg_per_v = plant::JointVector::Zero(n);
  m.offset_deg = plant::JointVector::Zero(n);
  for (int j = 0; j < n; ++j) {
    const JointResult& r = result.joints[static_cast<std::size_t>(j)];
    if (r.status == JointStatus::kUnobservable) continue;
    if (r.status != JointStatus::kConverged || !std::isfinite(r.gain_deg_per_v) ||
        !std::isfinite(r.offset_deg) || r.gain_deg_per_v == 0.0) {
      throw std::invalid_argument("gravity compensation: joint " + std::to_string(j + 1) +
                                  " has no calibrated gain and offset (status " +
                                  std::string(r.status == JointStatus::kConverged
                                                  ? "converged, but not finite"
                                                  : "not converged") +
                                  "); recalibrate before compensating gravity");
    }
    m.gain_deg_per_v(j) = r.gain_deg_per_v;
    m.offset_deg(j) = r.offset_deg;
  }
  m.first_moment_kg_m.resize(m.chain.terms);
  for (int c = 0; c < m.chain.terms; ++c) {
    const GravityTerm& t = result.gravity_model[static_cast<std::size_t>(c)];
    const auto uc = static_cast<std::size_t>(c);
    const Eigen::Vector3d d(t.direction[0], t.direction[1], t.direction[2]);
    if (t.joint != m.chain.term_joint[uc] + 1 || !(d - m.chain.term_direction[uc]).isZero(1e-9) ||
        !std::isfinite(t.first_moment_kg_m)) {
      throw std::invalid_argument("gravity compensation: gravity term " + std::to_string(c + 1) +
                                  " does not match the device's structure or is not finite");
    }
    m.first_moment_kg_m(c) = t.first_moment_kg_m;
  }
  return m;
}

void holding_torque(const GravityCompensationModel& model, GravityCompensationData& data,
                    const plant::JointVector& position_v, plant::JointVector& torque_n_m) {
  const int n = model.chain.joints;
  data.theta_rad.resize(n);
  for (int j = 0; j < n; ++j) {
    data.theta_rad(j) =
        (model.gain_deg_per_v(j) * position_v(j) + model.offset_deg(j)) * kRadPerDeg;
  }
  forward_kinematics(model.chain, data.chain, data.theta_rad);
  gravity_regressor(model.chain, data.chain, data.regressor);
  torque_n_m.resize(n);
  for (int j = 0; j < n; ++j) {
    // The regressor holds torques towards +theta; +q is the other way where the gain is negative.
    const double towards_theta = data.regressor.row(j).dot(model.first_moment_kg_m);
    torque_n_m(j) = model.gain_deg_per_v(j) < 0.0 ? -towards_theta : towards_theta;
  }
}

}  // namespace gravitas::estimator
