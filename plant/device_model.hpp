#pragma once
// The full truth of a simulated device: what the datasheet says (DeviceDescription) plus what
// only the simulator knows (true masses, sensor calibration, friction, noise). Loaded from a
// documented TOML file (plant/devices/*.toml); see device_loader.hpp.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "plant/device_description.hpp"

namespace gravitas::plant {

/// Rigid body attached to a joint frame (it moves with the joint angle).
struct LinkInertia {
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();          ///< in the joint frame
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();  ///< about the COM, joint frame
};

/// One tendon of the pull-pull pair (both tendons of a joint are alike).
struct TendonTruth {
  double stiffness_n_per_m = 0.0;
  double damping_n_s_per_m = 0.0;
};

struct MotorTruth {
  double rotor_inertia_kg_m2 = 0.0;
  double torque_constant_n_m_per_a = 0.0;
  double current_limit_a = 0.0;
  double coulomb_friction_n_m = 0.0;
  double viscous_friction_n_m_s_per_rad = 0.0;
  double coulomb_velocity_scale_rad_per_s = 0.5;  ///< see JointFrictionTruth
};

/// Friction at the joint (bearing, tendon over pulleys), in joint torque.
struct JointFrictionTruth {
  double coulomb_n_m = 0.0;
  double viscous_n_m_s_per_rad = 0.0;
  /// Velocity scale v_s of the smooth Coulomb model F v / sqrt(v^2 + v_s^2): the regularisation
  /// that keeps the friction law Lipschitz for a fixed-step integrator.
  double coulomb_velocity_scale_rad_per_s = 0.01;
};

/// The analog joint sensor: theta_deg = gain_deg_per_v * q_v + offset_deg when healthy.
struct SensorTruth {
  double gain_deg_per_v = 0.0;
  double offset_deg = 0.0;
  double position_noise_v = 0.0;             ///< Gaussian, standard deviation per sample
  double differentiator_bandwidth_hz = 0.0;  ///< first-order low-pass of the derivative
  double velocity_noise_v = 0.0;             ///< at the differentiator output, per sample
  int adc_bits = 16;  ///< ADC span and differentiator gain are in the JointDescription
};

/// Mechanical end stops (a stiff spring-damper beyond the joint limits).
struct EndStopTruth {
  double stiffness_n_m_per_rad = 0.0;
  double damping_n_m_s_per_rad = 0.0;
};

struct JointTruth {
  LinkInertia link;
  TendonTruth tendon;
  MotorTruth motor;  ///< both motors of the joint are alike
  JointFrictionTruth friction;
  SensorTruth sensor;
  EndStopTruth end_stop;
};

/// The explicit Runge-Kutta method of the simulator (plant/integrator_tableau.hpp).
enum class Integrator : std::uint8_t {
  kClassicRk4,         ///< "rk4-classic": four stages
  kLowDissipationRk4,  ///< "rk4-low-dissipation": six stages, order 4, |R(iy)|^2 = 1 - O(y^10)
};

[[nodiscard]] std::string_view to_string(Integrator integrator);
[[nodiscard]] std::optional<Integrator> integrator_from_string(std::string_view name);

/// Manufacturing tolerances of a model: half-widths of the bands a unit's true values fall in
/// (plant/unit_variation.hpp draws a unit). Relative ones are fractions of the nominal value.
struct ManufacturingTolerances {
  bool enabled = false;  ///< false: every unit is the nominal one
  double sensor_gain_relative = 0.0;
  double sensor_offset_deg = 0.0;
  double mass_relative = 0.0;      ///< link mass and inertia together
  double friction_relative = 0.0;  ///< each Coulomb and viscous coefficient, joint and motor
  double tendon_stiffness_relative = 0.0;
  double torque_constant_relative = 0.0;
};

struct DeviceModel {
  DeviceDescription description;
  std::vector<JointTruth> joints;  ///< same size and order as description.joints
  Integrator integrator = Integrator::kLowDissipationRk4;
  int substeps = 1;                    ///< integration steps inside one sampling period
  ManufacturingTolerances tolerances;  ///< unit-to-unit variation (off when not in the file)
  std::string source;                  ///< file path or "embedded:<name>", for error messages
};

/// Throws std::invalid_argument naming the source, the key and what is wrong.
void validate(const DeviceModel& model);

}  // namespace gravitas::plant
