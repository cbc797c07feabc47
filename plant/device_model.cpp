#include "plant/device_model.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gravitas::plant {
namespace {

// Ranges beyond "positive" and "finite" (docs/PLANT.md lists them all), each one where a value
// outside made a cycle throw, run out of memory or take minutes.
constexpr double kMinPeriodS = 1e-4;  // s: 10 kHz sampling
constexpr double kMaxPeriodS = 2e-3;  // s: 500 Hz sampling
constexpr int kMaxSubsteps = 100;
constexpr double kMinComDistanceM = 1e-6;  // m: |link.com_m|
constexpr double kMaxComDistanceM = 10.0;
constexpr double kMinGravity = 1.0;  // m/s^2
constexpr double kMaxGravity = 50.0;
constexpr double kMinSensorGain = 0.01;  // |deg/V|
constexpr double kMaxSensorGain = 1000.0;

std::string number_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

[[noreturn]] void fail(const DeviceModel& model, std::size_t joint, std::string_view key,
                       std::string_view what) {
  std::ostringstream msg;
  msg << model.source << ": joint " << joint + 1;
  if (joint < model.description.joints.size()) {
    msg << " (" << model.description.joints[joint].name << ")";
  }
  msg << ": key '" << key << "' " << what;
  throw std::invalid_argument(msg.str());
}

void require_positive(const DeviceModel& model, std::size_t joint, std::string_view key,
                      double value) {
  if (!std::isfinite(value) || value <= 0.0) fail(model, joint, key, "must be a positive number");
}

void require_non_negative(const DeviceModel& model, std::size_t joint, std::string_view key,
                          double value) {
  if (!std::isfinite(value) || value < 0.0) fail(model, joint, key, "must be >= 0");
}

}  // namespace

std::string_view to_string(Integrator integrator) {
  switch (integrator) {
    case Integrator::kClassicRk4:
      return "rk4-classic";
    case Integrator::kLowDissipationRk4:
      return "rk4-low-dissipation";
  }
  return "unknown";
}

std::optional<Integrator> integrator_from_string(std::string_view name) {
  for (const Integrator i : {Integrator::kClassicRk4, Integrator::kLowDissipationRk4}) {
    if (to_string(i) == name) return i;
  }
  return std::nullopt;
}

void validate(const DeviceModel& model) {
  const DeviceDescription& d = model.description;
  const auto where = [&](std::string_view key, std::string_view what) {
    throw std::invalid_argument(model.source + ": key '" + std::string(key) + "' " +
                                std::string(what));
  };
  if (d.joints.empty()) where("joint", "must list at least one [[joint]]");
  if (d.joint_count() > kMaxJoints) {
    where("joint", "lists " + std::to_string(d.joint_count()) + " joints; at most " +
                       std::to_string(kMaxJoints) + " are supported");
  }
  if (model.joints.size() != d.joints.size()) where("joint", "truth and description disagree");
  // A shorter period multiplies every buffer and loop of a cycle (1e-6 s: gigabytes); a longer
  // one leaves the estimator's load-reversal probe (15 Hz) under 20 samples per period.
  if (!(d.period_s >= kMinPeriodS && d.period_s <= kMaxPeriodS)) {
    where("period_s", "is " + number_text(d.period_s) + " s; it must be in [" +
                          number_text(kMinPeriodS) + ", " + number_text(kMaxPeriodS) +
                          "] s (500 Hz to 10 kHz sampling)");
  }
  // Each substep costs a full integration step: 100 of them already make a cycle 100 times
  // longer (two-link at 1000: a minute a cycle).
  if (model.substeps < 1 || model.substeps > kMaxSubsteps) {
    where("substeps", "is " + std::to_string(model.substeps) + "; it must be in [1, " +
                          std::to_string(kMaxSubsteps) + "]");
  }
  if (!d.gravity_m_per_s2.allFinite() || !(d.gravity_m_per_s2.norm() >= kMinGravity) ||
      !(d.gravity_m_per_s2.norm() <= kMaxGravity)) {
    where("gravity_m_per_s2", "has magnitude " + number_text(d.gravity_m_per_s2.norm()) +
                                  " m/s^2; it must be in [" + number_text(kMinGravity) + ", " +
                                  number_text(kMaxGravity) +
                                  "] m/s^2 (the calibration identifies the sensors by gravity)");
  }
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    const JointDescription& jd = d.joints[j];
    const JointTruth& jt = model.joints[j];
    if (jd.name.empty()) fail(model, j, "name", "must not be empty");
    if (!(jd.limit_min_v < jd.limit_max_v)) {
      fail(model, j, "limit_min_v", "must be below limit_max_v");
    }
    if (!(jd.adc_min_v < jd.adc_max_v))
      fail(model, j, "sensor.adc_min_v", "must be below adc_max_v");
    if (jd.limit_min_v < jd.adc_min_v || jd.limit_max_v > jd.adc_max_v) {
      fail(model, j, "limit_min_v", "joint limits must lie inside the ADC span");
    }
    require_positive(model, j, "sensor.differentiator_gain_s", jd.differentiator_gain_s);
    require_non_negative(model, j, "velocity_limit_v_per_s", jd.velocity_limit_v_per_s);
    const TransmissionDatasheet& t = jd.transmission;
    require_positive(model, j, "tendon.joint_drum_radius_m", t.joint_drum_radius_m);
    require_positive(model, j, "tendon.motor_capstan_radius_m", t.motor_capstan_radius_m);
    require_positive(model, j, "motor.torque_constant_n_m_per_a", t.torque_constant_n_m_per_a);
    require_positive(model, j, "motor.current_limit_a", t.current_limit_a);
    require_non_negative(model, j, "tendon.pretension_n", t.pretension_n);
    // Gravity acting on each link is what the calibration measures: a massless link, or one
    // whose centre of mass lies on its axis, gives it nothing to measure.
    require_positive(model, j, "link.mass_kg", jt.link.mass_kg);
    const double com_distance = jt.link.com_m.allFinite() ? jt.link.com_m.stableNorm() : 0.0;
    if (!(com_distance >= kMinComDistanceM && com_distance <= kMaxComDistanceM)) {
      fail(model, j, "link.com_m",
           "lies " + number_text(com_distance) + " m from the joint axis; it must lie " +
               number_text(kMinComDistanceM) + " to " + number_text(kMaxComDistanceM) +
               " m off it (not [0, 0, 0]: gravity must load the joint)");
    }
    const Eigen::Matrix3d& inertia = jt.link.inertia_kg_m2;
    if (!inertia.allFinite() || !inertia.isApprox(inertia.transpose())) {
      fail(model, j, "link.inertia_kg_m2", "must be a finite symmetric tensor");
    }
    const Eigen::Vector3d principal =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia, Eigen::EigenvaluesOnly)
            .eigenvalues();
    if (principal.minCoeff() < 0.0 || principal(0) + principal(1) < principal(2) * (1 - 1e-9)) {
      fail(model, j, "link.inertia_kg_m2",
           "is not physical (needs non-negative principal moments obeying the triangle "
           "inequality)");
    }
    require_positive(model, j, "tendon.stiffness_n_per_m", jt.tendon.stiffness_n_per_m);
    require_non_negative(model, j, "tendon.damping_n_s_per_m", jt.tendon.damping_n_s_per_m);
    require_positive(model, j, "motor.rotor_inertia_kg_m2", jt.motor.rotor_inertia_kg_m2);
    require_non_negative(model, j, "motor.coulomb_friction_n_m", jt.motor.coulomb_friction_n_m);
    require_non_negative(model, j, "motor.viscous_friction_n_m_s_per_rad",
                         jt.motor.viscous_friction_n_m_s_per_rad);
    require_positive(model, j, "motor.coulomb_velocity_scale_rad_per_s",
                     jt.motor.coulomb_velocity_scale_rad_per_s);
    require_non_negative(model, j, "friction.coulomb_n_m", jt.friction.coulomb_n_m);
    require_non_negative(model, j, "friction.viscous_n_m_s_per_rad",
                         jt.friction.viscous_n_m_s_per_rad);
    require_positive(model, j, "friction.coulomb_velocity_scale_rad_per_s",
                     jt.friction.coulomb_velocity_scale_rad_per_s);
    const double gain = jt.sensor.gain_deg_per_v;
    if (!(std::abs(gain) >= kMinSensorGain && std::abs(gain) <= kMaxSensorGain)) {
      fail(model, j, "sensor.gain_deg_per_v",
           "is " + number_text(gain) + "; its magnitude must be in [" +
               number_text(kMinSensorGain) + ", " + number_text(kMaxSensorGain) +
               "] deg/V (either sign)");
    }
    if (!std::isfinite(jt.sensor.offset_deg)) fail(model, j, "sensor.offset_deg", "must be finite");
    require_non_negative(model, j, "sensor.position_noise_v", jt.sensor.position_noise_v);
    require_non_negative(model, j, "sensor.velocity_noise_v", jt.sensor.velocity_noise_v);
    require_positive(model, j, "sensor.differentiator_bandwidth_hz",
                     jt.sensor.differentiator_bandwidth_hz);
    if (jt.sensor.adc_bits < 8 || jt.sensor.adc_bits > 24) {
      fail(model, j, "sensor.adc_bits", "must be in [8, 24]");
    }
    require_non_negative(model, j, "end_stop.stiffness_n_m_per_rad",
                         jt.end_stop.stiffness_n_m_per_rad);
    require_non_negative(model, j, "end_stop.damping_n_m_s_per_rad",
                         jt.end_stop.damping_n_m_s_per_rad);
  }
}

}  // namespace gravitas::plant
