#pragma once
// What a calibration may know about a device a priori: its kinematic structure (CAD), the
// datasheet values of its transmission, its joint limits in sensor volts, and the direction of
// gravity. Everything the calibration is meant to find (sensor gain and offset, masses, friction)
// is deliberately absent.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace gravitas::plant {

inline constexpr int kMaxJoints = 6;

/// Joint-space vector with at most kMaxJoints entries; fixed storage, so no heap allocation.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxJoints, 1>;
/// Joint-space square matrix with fixed storage.
using JointMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxJoints, kMaxJoints>;

/// Fixed placement of a joint frame in its parent's frame at zero joint angle. The joint rotates
/// about the z axis of its own frame by the joint angle theta (right hand).
struct JointPlacement {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();      ///< in the parent frame
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< parent-from-joint, at theta = 0
};

/// Datasheet values of one joint's pull-pull transmission.
struct TransmissionDatasheet {
  double joint_drum_radius_m = 0.0;
  double motor_capstan_radius_m = 0.0;
  double torque_constant_n_m_per_a = 0.0;
  double current_limit_a = 0.0;
  double pretension_n = 0.0;  ///< nominal tendon tension at rest (held by the drive's bias)
};

/// The a-priori knowledge of one joint.
struct JointDescription {
  std::string name;
  JointPlacement placement;
  /// Unit vector from the joint axis towards the link's centre of mass, in the joint frame (CAD).
  /// Gravity reveals the direction of the centre of mass, not the kinematic zero; this angle
  /// relates the two, as the structure is known (paper, section 4).
  Eigen::Vector3d com_direction = Eigen::Vector3d::UnitX();
  double limit_min_v = -8.0;  ///< sensor voltage at one mechanical stop
  double limit_max_v = 8.0;   ///< sensor voltage at the other
  double adc_min_v = -10.0;   ///< ADC input span
  double adc_max_v = 10.0;
  /// Differentiator output volts per (sensor volt per second); read() already divides by it.
  double differentiator_gain_s = 0.1;
  /// Fastest the joint may be driven, sensor volts per second (0: not stated), as the datasheet
  /// or a driver states it. The calibration brakes a joint read faster than this.
  double velocity_limit_v_per_s = 0.0;
  TransmissionDatasheet transmission;
};

struct DeviceDescription {
  std::string name;
  double period_s = 1e-3;
  /// Gravity in the base frame (the device is mounted level; magnitude and direction known).
  Eigen::Vector3d gravity_m_per_s2{0.0, -9.81, 0.0};
  std::vector<JointDescription> joints;

  [[nodiscard]] int joint_count() const { return static_cast<int>(joints.size()); }
};

}  // namespace gravitas::plant
